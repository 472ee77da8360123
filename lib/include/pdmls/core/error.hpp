#pragma once
/// @file
/// The one exception type of pdmls, and the checks that throw it.
///
/// Every failure names the function (or option, file, query) that failed, the bad value
/// and what would have been valid. Its kind says whose fault it is: `input` (exit code 2:
/// the caller asked for something invalid) or `numerics` (exit code 3: the input was
/// well-formed but the computation cannot be trusted, e.g. a singular moment matrix or an
/// unstable time step).

#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace pdmls {

enum class ErrorKind { input, numerics };

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  [[nodiscard]] ErrorKind kind() const noexcept { return kind_; }
  /// The process exit code this error maps to: 2 for bad input, 3 for numerical trouble.
  [[nodiscard]] int exit_code() const noexcept { return kind_ == ErrorKind::input ? 2 : 3; }

 private:
  ErrorKind kind_;
};

/// Throws an input error (exit code 2) with a formatted message.
template <class... Args>
[[noreturn]] void fail_input(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(ErrorKind::input, fmt::format(format, std::forward<Args>(args)...));
}

/// Throws a numerics error (exit code 3) with a formatted message.
template <class... Args>
[[noreturn]] void fail_numerics(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(ErrorKind::numerics, fmt::format(format, std::forward<Args>(args)...));
}

/// Checks a precondition on caller-supplied input; the message is only formatted on failure.
template <class... Args>
void require(bool ok, fmt::format_string<Args...> format, Args&&... args) {
  if (!ok) fail_input(format, std::forward<Args>(args)...);
}

}  // namespace pdmls
