#include "pdmls/fit/weight.hpp"

#include <array>
#include <cmath>

#include "pdmls/core/error.hpp"
#include "weight_kernels.hpp"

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

double Weight::operator()(double d) const noexcept {
  if (d > 1.0) return 0.0;
  switch (kind) {
    case WeightKind::exponential: return detail::weight_inside<WeightKind::exponential>(d, alpha);
    case WeightKind::exponential_shifted: return detail::weight_inside<WeightKind::exponential_shifted>(d, alpha);
    case WeightKind::cubic_spline: return detail::weight_inside<WeightKind::cubic_spline>(d, alpha);
    case WeightKind::quartic_spline: return detail::weight_inside<WeightKind::quartic_spline>(d, alpha);
  }
  return 0.0;
}

double Weight::derivative(double d) const noexcept {
  if (d > 1.0) return 0.0;
  switch (kind) {
    case WeightKind::exponential: return detail::weight_derivative_inside<WeightKind::exponential>(d, alpha);
    case WeightKind::exponential_shifted:
      return detail::weight_derivative_inside<WeightKind::exponential_shifted>(d, alpha);
    case WeightKind::cubic_spline: return detail::weight_derivative_inside<WeightKind::cubic_spline>(d, alpha);
    case WeightKind::quartic_spline: return detail::weight_derivative_inside<WeightKind::quartic_spline>(d, alpha);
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
