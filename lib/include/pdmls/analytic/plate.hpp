#pragma once
/// @file
/// Uniaxial tension of a free plate (paper Eq. 31): u_x = p x / E, u_y = -nu p y / E.

#include "pdmls/core/types.hpp"

namespace pdmls {

struct PlateTension {
  double stress = 200e6;          ///< p [Pa]
  double youngs_modulus = 200e9;  ///< E [Pa]
  double poisson_ratio = 1.0 / 3.0;

  [[nodiscard]] Vec<2> displacement(const Vec<2>& x) const {
    return {stress * x[0] / youngs_modulus, -poisson_ratio * stress * x[1] / youngs_modulus};
  }
  /// (eps_xx, eps_yy): uniform.
  [[nodiscard]] Vec<2> strain() const {
    return {stress / youngs_modulus, -poisson_ratio * stress / youngs_modulus};
  }
};

}  // namespace pdmls
