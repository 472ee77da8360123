#pragma once
// The whole text of an input file (private to the io readers): one message for a missing
// or unreadable file, whichever reader opens it.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "pdmls/core/error.hpp"

namespace pdmls::detail {

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    fail_input("cannot open '{}': {}", path.string(),
               std::filesystem::exists(path, ec) ? "not readable" : "no such file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail_input("cannot read '{}'", path.string());
  return std::move(text).str();
}

}  // namespace pdmls::detail
