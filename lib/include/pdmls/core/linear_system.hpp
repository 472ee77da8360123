#pragma once
/// @file
/// A linear second-order system M u'' + K u = 0: the vocabulary between the discretisations that
/// produce one (pd/, fem/) and the exact modal integrator that consumes it (time/modal.hpp).

#include <vector>

#include <Eigen/SparseCore>

namespace pdmls {

/// M u'' + K u = 0 on `free_dofs`; the other DOFs are held at 0. K symmetric positive
/// semi-definite, M symmetric positive definite (both in force units, e.g. N/m and kg).
struct LinearSystem {
  Eigen::SparseMatrix<double> stiffness;  ///< K (all DOFs)
  Eigen::SparseMatrix<double> mass;       ///< M (all DOFs)
  std::vector<Eigen::Index> free_dofs;    ///< ascending
};

}  // namespace pdmls
