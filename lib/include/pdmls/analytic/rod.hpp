#pragma once
/// @file
/// Longitudinal vibration of a rod fixed at x = 0 and free at x = L, released from the
/// uniform strain u(x, 0) = eps0 x at rest (paper Eq. 30; Madenci & Oterkus Sec. 8.1).

#include <vector>

#include <Eigen/Core>

namespace pdmls {

struct RodVibration {
  double length = 1.0;            ///< L [m]
  double initial_strain = 1e-3;   ///< eps0
  double wave_speed = 0.0;        ///< c = sqrt(E / rho) [m/s]

  /// Eq. 30 with `terms` terms n = 0..terms-1 (the paper prints it for L = 1; here
  /// sin((2n+1) pi x / (2L)) and cos(c (2n+1) pi t / (2L))). Converges like 1/terms.
  [[nodiscard]] double series(double x, double t, int terms) const;

  /// The same solution in closed form: d'Alembert, u = (F(x - ct) + F(x + ct)) / 2 with F the
  /// initial shape extended oddly about x = 0 and evenly about x = L (a triangle wave of
  /// period 4L and amplitude eps0 L). Exact to rounding.
  [[nodiscard]] double displacement(double x, double t) const;
  /// du/dt in closed form.
  [[nodiscard]] double velocity(double x, double t) const;
  /// displacement() at the points `x` (columns) at t = k dt, k = 0..outputs (rows).
  [[nodiscard]] Eigen::MatrixXd history(const std::vector<double>& x, double dt, long outputs) const;
};

}  // namespace pdmls
