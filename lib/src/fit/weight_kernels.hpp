#pragma once
/// @file
/// Inline weight formulas shared by Weight (weight.cpp) and the MLS kernels (mls.cpp), so
/// the hot loop over neighbours inlines them instead of calling across translation units.

#include <cmath>

#include "pdmls/fit/weight.hpp"

namespace pdmls::detail {

/// w(d) for d <= 1 (the caller handles d > 1).
template <WeightKind Kind>
inline double weight_inside(double d, double alpha) noexcept {
  if constexpr (Kind == WeightKind::exponential) {
    const double s = d / alpha;
    return std::exp(-s * s);
  } else if constexpr (Kind == WeightKind::exponential_shifted) {
    // w = (exp(-(d/a)^2) - e1) / (1 - e1), e1 = exp(-1/a^2). For a > 1 both exponentials are
    // close to 1 and their difference cancels, so it is written there as
    // e1 expm1((1 - d^2)/a^2) / (-expm1(-1/a^2)); for a <= 1 that form could overflow
    // (expm1 of up to 1/a^2) and the plain form is accurate (1 - e1 >= 1 - 1/e).
    const double ia2 = 1.0 / (alpha * alpha);
    if (ia2 >= 1.0) return (std::exp(-d * d * ia2) - std::exp(-ia2)) / -std::expm1(-ia2);
    return std::exp(-ia2) * std::expm1((1.0 - d * d) * ia2) / -std::expm1(-ia2);
  } else if constexpr (Kind == WeightKind::cubic_spline) {
    if (d <= 0.5) return 2.0 / 3.0 - 4.0 * d * d + 4.0 * d * d * d;
    return 4.0 / 3.0 - 4.0 * d + 4.0 * d * d - 4.0 / 3.0 * d * d * d;
  } else {
    const double d2 = d * d;
    return 1.0 - 6.0 * d2 + 8.0 * d2 * d - 3.0 * d2 * d2;
  }
}

/// dw/dd for d <= 1 (left derivative at the breakpoints).
template <WeightKind Kind>
inline double weight_derivative_inside(double d, double alpha) noexcept {
  if constexpr (Kind == WeightKind::exponential) {
    const double s = d / alpha;
    return -2.0 * d / (alpha * alpha) * std::exp(-s * s);
  } else if constexpr (Kind == WeightKind::exponential_shifted) {
    const double ia2 = 1.0 / (alpha * alpha);
    return -2.0 * d * ia2 * std::exp(-d * d * ia2) / -std::expm1(-ia2);
  } else if constexpr (Kind == WeightKind::cubic_spline) {
    if (d <= 0.5) return -8.0 * d + 12.0 * d * d;
    return -4.0 + 8.0 * d - 4.0 * d * d;
  } else {
    return -12.0 * d + 24.0 * d * d - 12.0 * d * d * d;
  }
}

}  // namespace pdmls::detail
