#pragma once
/// @file
/// Whether a fit at one point can be trusted: shared by MLS and least squares.

namespace pdmls {

enum class FitStatus {
  ok,
  too_few_neighbours,  ///< fewer nodes with nonzero weight than basis terms
  singular,            ///< matrix numerically rank deficient (e.g. collinear nodes with a 2D basis)
  ill_conditioned,     ///< full rank, but condition number above the caller's threshold
};

/// "ok", "too_few_neighbours", "singular", "ill_conditioned".
[[nodiscard]] const char* to_string(FitStatus status) noexcept;

}  // namespace pdmls
