#pragma once
/// @file
/// Exact time integration of a linear system M u'' + K u = 0 by modal superposition.

#include <vector>

#include <Eigen/Core>

#include "pdmls/core/linear_system.hpp"
#include "pdmls/core/types.hpp"

namespace pdmls {

/// u(t) at chosen DOFs of one initial state: u(t) = S (a cos(omega t) + b sin(omega t) / omega).
class ModalSolution {
 public:
  ModalSolution(Eigen::MatrixXd shapes, Eigen::VectorXd omega, Eigen::VectorXd a, Eigen::VectorXd b);
  /// Displacements at the chosen DOFs at time t [m].
  [[nodiscard]] Eigen::VectorXd at(double t) const;
  /// Rows k = 0..outputs: the displacements at t = k dt (the modal phases advance by a rotation
  /// per step, re-seeded exactly every 256 steps: rounding stays below 1e-13 of the amplitude).
  [[nodiscard]] Eigen::MatrixXd history(double dt, long outputs) const;

 private:
  Eigen::MatrixXd shapes_;  ///< chosen DOFs x modes
  Eigen::VectorXd omega_, a_, b_;
};

/// The modes of M u'' + K u = 0 on the free DOFs: a dense symmetric eigendecomposition of
/// M^(-1/2) K M^(-1/2) (diagonal M) or of the pencil (K, M) (general M). For a linear system the
/// modal superposition is exact: a reference free of any time-stepping error, independent of
/// CVODE; omega_max gives velocity Verlet's exact stability limit dt < 2 / omega_max.
class ModalDynamics {
 public:
  /// Throws Error(input) if K or M is not square of one size, a free DOF is out of range or
  /// repeated, or there are more than `max_dofs` free DOFs (O(n^3) work, O(n^2) memory);
  /// Error(numerics) if K or M is not symmetric or M not positive definite on the free DOFs.
  explicit ModalDynamics(const LinearSystem& system, bool with_vectors = true, Eigen::Index max_dofs = 8000);

  /// omega_k^2 [1/s^2], ascending (rounding can leave the smallest slightly negative: clamped to 0).
  [[nodiscard]] const Eigen::VectorXd& omega_squared() const noexcept { return omega_squared_; }
  /// omega_max [rad/s].
  [[nodiscard]] double max_angular_frequency() const noexcept;
  /// The exact u(t) at `dofs` from u(0) = u0, u'(0) = v0. The held DOFs must start at rest at 0
  /// (they stay there). Throws Error(input) otherwise, or if the modes were computed without vectors.
  [[nodiscard]] ModalSolution solution(const Dofs& u0, const Dofs& v0, const std::vector<Eigen::Index>& dofs) const;

 private:
  std::vector<Eigen::Index> free_;
  Eigen::SparseMatrix<double> mass_;  ///< M on the free DOFs
  Eigen::VectorXd omega_squared_;
  Eigen::MatrixXd vectors_;  ///< M-orthonormal mode shapes on the free DOFs (columns)
  Eigen::Index dofs_ = 0;
};

}  // namespace pdmls
