#pragma once
/// @file
/// Fixed-size vector types shared by every part: one code path for 1D, 2D and 3D.

#include <vector>

#include <Eigen/Core>

namespace pdmls {

/// A point or vector in Dim dimensions.
template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

/// A set of points; index i is point i everywhere in the library.
template <int Dim>
using Points = std::vector<Vec<Dim>>;

/// Flat degree-of-freedom vector: component d of point i is entry `Dim * i + d`.
using Dofs = Eigen::VectorXd;

}  // namespace pdmls
