#pragma once
/// @file
/// Compactly supported MLS weight functions of the normalised distance d = r / R.

#include <string>
#include <string_view>

namespace pdmls {

enum class WeightKind {
  exponential,          ///< paper Eq. 27: exp(-(d/alpha)^2) for d <= 1, else 0 (jumps at d = 1)
  exponential_shifted,  ///< (exp(-(d/a)^2) - exp(-(1/a)^2)) / (1 - exp(-(1/a)^2)): continuous at d = 1
  cubic_spline,         ///< paper Eq. 28
  quartic_spline,       ///< paper Eq. 29: 1 - 6d^2 + 8d^3 - 3d^4
};

/// A weight function w(d), d = r / R >= 0; w(d) = 0 for d > 1 for every kind.
struct Weight {
  WeightKind kind = WeightKind::cubic_spline;
  double alpha = 0.4;  ///< shape parameter of the exponential kinds; ignored by the splines

  /// w(d). Precondition d >= 0.
  [[nodiscard]] double operator()(double d) const noexcept;
  /// dw/dd (one-sided at the breakpoints; 0 for d > 1).
  [[nodiscard]] double derivative(double d) const noexcept;
  /// True for the exponential kinds (the ones alpha applies to).
  [[nodiscard]] bool uses_alpha() const noexcept;

  /// The command-line name: "exponential", "exponential-shifted", "cubic-spline", "quartic-spline".
  [[nodiscard]] std::string name() const;
  /// Parses a command-line name; throws Error(input) naming the bad name and the valid ones,
  /// or a non-positive alpha for an exponential kind.
  static Weight parse(std::string_view name, double alpha = 0.4);
};

}  // namespace pdmls
