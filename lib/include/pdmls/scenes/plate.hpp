#pragma once
/// @file
/// Scene 2 of the paper (Sec. 4.3; Madenci & Oterkus Sec. 8.3): a free rectangular plate in
/// plane stress pulled by body-force boundary layers. Shared by the plate study, the error
/// budget and the benchmarks.

#include "pdmls/analytic/plate.hpp"
#include "pdmls/pd/body.hpp"

namespace pdmls {

/// The plate: `points_x` x `points_y` cells of size dx centred on the origin (point at each
/// cell centre, axis x fastest), thickness h = dx, V = dx^3, horizon delta = horizon_factor dx,
/// c = 9E / (pi h delta^3). The load p is a body force b_x = -p/dx on the first column and
/// +p/dx on the last (one column of points at each end; the force per unit thickness over a
/// column is p times the plate's width). No displacement is constrained.
struct PlateScene {
  int points_x = 100;             ///< points along x (length L = points_x dx)
  int points_y = 50;              ///< points along y (width W = points_y dx)
  double dx = 0.01;               ///< spacing [m]
  double horizon_factor = 3.015;  ///< delta / dx
  double youngs_modulus = 200e9;  ///< E [Pa]
  double density = 7850.0;        ///< rho [kg/m^3] (the static solution does not depend on it)
  double stress = 200e6;          ///< applied tension p [Pa]
  bool surface_correction = true;
  bool partial_volume = true;

  /// Throws Error(input) naming the first bad field.
  void validate() const;
  [[nodiscard]] double length() const { return points_x * dx; }
  [[nodiscard]] double width() const { return points_y * dx; }
  [[nodiscard]] double thickness() const { return dx; }
  [[nodiscard]] double horizon() const { return horizon_factor * dx; }
  [[nodiscard]] double micromodulus() const;
  /// Whether x lies on the plate [-L/2, L/2] x [-W/2, W/2].
  [[nodiscard]] bool contains(const Vec<2>& x) const;

  [[nodiscard]] Points<2> points() const;
  [[nodiscard]] BodySetup<2> setup() const;
  /// The body with the boundary-layer body forces set.
  [[nodiscard]] Body<2> body() const;
  /// Eq. 31 with the scene's p and E and the bond-based nu = 1/3.
  [[nodiscard]] PlateTension analytic() const;
  /// Eq. 31 at every point (DOF layout of the body).
  [[nodiscard]] Dofs analytic_displacement() const;
  /// The book's fictitious ADR mass, lambda = 1/4 dt^2 (pi delta^2 h) c / dx * 5
  /// [kg/m^3 for dt in s]: 1/4 dt^2 times the bound c (pi delta^2 h) / dx on a family's
  /// sum_j c V_j / |xi| (every bond at least dx long), times the book's safety factor 5.
  [[nodiscard]] double adr_mass(double dt = 1.0) const;
};

}  // namespace pdmls
