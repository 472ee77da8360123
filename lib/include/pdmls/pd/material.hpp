#pragma once
/// @file
/// Bond-based PD material constants per dimension. Bond-based PD fixes Poisson's ratio
/// (1/3 in 2D plane stress, 1/4 in 3D); the micromodulus makes the PD strain energy of a
/// point with a full horizon equal the classical one (Silling & Askari 2005; Madenci &
/// Oterkus 2014, Ch. 2).

#include <numbers>

#include "pdmls/core/error.hpp"

namespace pdmls {

/// Poisson's ratio bond-based PD implies in Dim dimensions (1D: none, reported as 0).
template <int Dim>
constexpr double bond_based_poisson_ratio() {
  if constexpr (Dim == 1) return 0.0;
  if constexpr (Dim == 2) return 1.0 / 3.0;
  return 0.25;
}

/// Micromodulus c [N/m^6 in 3D units: force density per unit stretch per unit volume]:
/// 1D `2E / (A delta^2)` (A = cross-section), 2D plane stress `9E / (pi h delta^3)` (h = thickness),
/// 3D `18K / (pi delta^4)` with K = E / (3 (1 - 2 nu)), nu = 1/4. `thickness` is A in 1D, h in 2D,
/// ignored in 3D.
template <int Dim>
double micromodulus(double youngs_modulus, double horizon, double thickness = 1.0) {
  require(youngs_modulus > 0.0, "micromodulus: Young's modulus must be positive, got {}", youngs_modulus);
  require(horizon > 0.0, "micromodulus: horizon must be positive, got {}", horizon);
  require(Dim == 3 || thickness > 0.0, "micromodulus: thickness/area must be positive, got {}", thickness);
  const double d = horizon;
  if constexpr (Dim == 1) return 2.0 * youngs_modulus / (thickness * d * d);
  if constexpr (Dim == 2) return 9.0 * youngs_modulus / (std::numbers::pi * thickness * d * d * d);
  const double nu = bond_based_poisson_ratio<3>();
  const double bulk = youngs_modulus / (3.0 * (1.0 - 2.0 * nu));
  return 18.0 * bulk / (std::numbers::pi * d * d * d * d);
}

/// Classical strain energy density [J/m^3] of the uniaxial strain state u = eps x_d e_d:
/// `C11 eps^2 / 2` with C11 = E (1D), E / (1 - nu^2) (2D plane stress; 9E/8 for nu = 1/3),
/// E (1 - nu) / ((1 + nu)(1 - 2 nu)) (3D; 1.2 E for nu = 1/4).
template <int Dim>
double uniaxial_strain_energy_density(double youngs_modulus, double strain) {
  const double nu = bond_based_poisson_ratio<Dim>();
  double c11 = youngs_modulus;
  if constexpr (Dim == 2) c11 = youngs_modulus / (1.0 - nu * nu);
  if constexpr (Dim == 3) c11 = youngs_modulus * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
  return 0.5 * c11 * strain * strain;
}

/// Partial-volume factor of a bond of reference length `length` for node radius
/// `r = dx / 2` (Madenci & Oterkus): 1 up to `delta - r`, then linear down to 0 at
/// `delta + r`. Identical to LAMMPS peri's `(delta + lc/2 - r0) / lc` inside the horizon.
inline double partial_volume_factor(double length, double horizon, double node_radius) {
  if (length <= horizon - node_radius) return 1.0;
  if (length <= horizon + node_radius) return (horizon + node_radius - length) / (2.0 * node_radius);
  return 0.0;
}

}  // namespace pdmls
