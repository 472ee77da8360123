#include "pdmls/fit/weight.hpp"

#include <array>
#include <cmath>

#include "pdmls/core/error.hpp"

namespace pdmls {
namespace {

struct NamedKind {
  const char* name;
  WeightKind kind;
};
constexpr std::array<NamedKind, 4> kNames{{
    {"exponential", WeightKind::exponential},
    {"exponential-shifted", WeightKind::exponential_shifted},
    {"cubic-spline", WeightKind::cubic_spline},
    {"quartic-spline", WeightKind::quartic_spline},
}};

}  // namespace

// The shifted exponential w = (exp(-(d/a)^2) - e1) / (1 - e1), e1 = exp(-1/a^2). For
// a > 1 both exponentials are close to 1 and their difference cancels, so it is written
// there as e1 expm1((1 - d^2)/a^2) / (-expm1(-1/a^2)); for a <= 1 that form could overflow
// (expm1 of up to 1/a^2) and the plain form is accurate (1 - e1 >= 1 - 1/e).
double Weight::operator()(double d) const noexcept {
  if (d > 1.0) return 0.0;
  switch (kind) {
    case WeightKind::exponential: {
      const double s = d / alpha;
      return std::exp(-s * s);
    }
    case WeightKind::exponential_shifted: {
      const double ia2 = 1.0 / (alpha * alpha);
      if (ia2 >= 1.0) return (std::exp(-d * d * ia2) - std::exp(-ia2)) / -std::expm1(-ia2);
      return std::exp(-ia2) * std::expm1((1.0 - d * d) * ia2) / -std::expm1(-ia2);
    }
    case WeightKind::cubic_spline:
      if (d <= 0.5) return 2.0 / 3.0 - 4.0 * d * d + 4.0 * d * d * d;
      return 4.0 / 3.0 - 4.0 * d + 4.0 * d * d - 4.0 / 3.0 * d * d * d;
    case WeightKind::quartic_spline: {
      const double d2 = d * d;
      return 1.0 - 6.0 * d2 + 8.0 * d2 * d - 3.0 * d2 * d2;
    }
  }
  return 0.0;
}

double Weight::derivative(double d) const noexcept {
  if (d > 1.0) return 0.0;
  switch (kind) {
    case WeightKind::exponential: {
      const double s = d / alpha;
      return -2.0 * d / (alpha * alpha) * std::exp(-s * s);
    }
    case WeightKind::exponential_shifted: {
      const double ia2 = 1.0 / (alpha * alpha);
      return -2.0 * d * ia2 * std::exp(-d * d * ia2) / -std::expm1(-ia2);
    }
    case WeightKind::cubic_spline:
      if (d <= 0.5) return -8.0 * d + 12.0 * d * d;
      return -4.0 + 8.0 * d - 4.0 * d * d;
    case WeightKind::quartic_spline:
      return -12.0 * d + 24.0 * d * d - 12.0 * d * d * d;
  }
  return 0.0;
}

bool Weight::uses_alpha() const noexcept {
  return kind == WeightKind::exponential || kind == WeightKind::exponential_shifted;
}

std::string Weight::name() const {
  for (const auto& entry : kNames)
    if (entry.kind == kind) return entry.name;
  return "unknown";
}

Weight Weight::parse(std::string_view name, double alpha) {
  for (const auto& entry : kNames) {
    if (name != entry.name) continue;
    const Weight weight{entry.kind, alpha};
    require(!weight.uses_alpha() || (std::isfinite(alpha) && alpha > 0.0),
            "weight '{}': alpha must be a positive finite number, got {}", name, alpha);
    return weight;
  }
  fail_input("unknown weight '{}': valid names are exponential, exponential-shifted, cubic-spline, "
             "quartic-spline",
             name);
}

}  // namespace pdmls
