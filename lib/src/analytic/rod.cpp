#include "pdmls/analytic/rod.hpp"

#include <cmath>
#include <numbers>

#include "pdmls/core/error.hpp"

namespace pdmls {
namespace {

// The initial shape eps0 x extended to a 4L-periodic triangle wave (odd about 0, even about L),
// and its slope.
double extended_shape(double s, double length, double eps0) {
  const double period = 4.0 * length;
  s = std::fmod(s, period);
  if (s < 0.0) s += period;
  if (s <= length) return eps0 * s;
  if (s <= 3.0 * length) return eps0 * (2.0 * length - s);
  return eps0 * (s - period);
}
double extended_slope(double s, double length, double eps0) {
  const double period = 4.0 * length;
  s = std::fmod(s, period);
  if (s < 0.0) s += period;
  return (s <= length || s > 3.0 * length) ? eps0 : -eps0;
}

}  // namespace

double RodVibration::series(double x, double t, int terms) const {
  require(terms > 0, "RodVibration::series: number of terms must be positive, got {}", terms);
  require(wave_speed > 0.0, "RodVibration: wave speed must be positive, got {}", wave_speed);
  const double pi = std::numbers::pi;
  double sum = 0.0;
  for (int n = terms - 1; n >= 0; --n) {  // smallest terms first
    const double m = 2.0 * n + 1.0;
    const double k = m * pi / (2.0 * length);
    const double sign = (n % 2 == 0) ? 1.0 : -1.0;
    sum += sign / (m * m) * std::sin(k * x) * std::cos(wave_speed * k * t);
  }
  return 8.0 * initial_strain * length / (pi * pi) * sum;
}

double RodVibration::displacement(double x, double t) const {
  require(wave_speed > 0.0, "RodVibration: wave speed must be positive, got {}", wave_speed);
  const double ct = wave_speed * t;
  return 0.5 * (extended_shape(x - ct, length, initial_strain) + extended_shape(x + ct, length, initial_strain));
}

double RodVibration::velocity(double x, double t) const {
  require(wave_speed > 0.0, "RodVibration: wave speed must be positive, got {}", wave_speed);
  const double ct = wave_speed * t;
  return 0.5 * wave_speed *
         (extended_slope(x + ct, length, initial_strain) - extended_slope(x - ct, length, initial_strain));
}

Eigen::MatrixXd RodVibration::history(const std::vector<double>& x, double dt, long outputs) const {
  require(dt > 0.0 && outputs >= 0, "RodVibration::history: dt = {} s and {} outputs", dt, outputs);
  Eigen::MatrixXd h(outputs + 1, static_cast<Eigen::Index>(x.size()));
  for (long k = 0; k <= outputs; ++k)
    for (std::size_t c = 0; c < x.size(); ++c)
      h(k, static_cast<Eigen::Index>(c)) = displacement(x[c], static_cast<double>(k) * dt);
  return h;
}

}  // namespace pdmls
