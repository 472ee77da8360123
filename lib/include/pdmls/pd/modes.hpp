#pragma once
/// @file
/// Small vibrations of a body about u = 0, solved exactly by its modes.

#include <vector>

#include <Eigen/Core>

#include "pdmls/pd/body.hpp"

namespace pdmls {

/// u(t) at chosen DOFs of one initial state: u(t) = S (a cos(omega t) + b sin(omega t) / omega).
class ModalSolution {
 public:
  ModalSolution(Eigen::MatrixXd shapes, Eigen::VectorXd omega, Eigen::VectorXd a, Eigen::VectorXd b)
      : shapes_(std::move(shapes)), omega_(std::move(omega)), a_(std::move(a)), b_(std::move(b)) {}
  /// Displacements at the chosen DOFs at time t [m].
  [[nodiscard]] Eigen::VectorXd at(double t) const;

 private:
  Eigen::MatrixXd shapes_;  ///< chosen DOFs x modes
  Eigen::VectorXd omega_, a_, b_;
};

/// The modes of rho u'' = K u on the free DOFs (K = linear_stiffness(body)): a dense symmetric
/// eigendecomposition of V^(1/2) (-K / rho) V^(-1/2) (V = point volumes; the scaling makes it
/// symmetric because every bond stiffness carries the partner's volume). In 1D the bond force is
/// exactly linear in u (as long as no bond inverts), so modal superposition is the exact
/// semi-discrete PD solution: a reference free of any time-stepping error, and omega_max gives
/// velocity Verlet's exact stability limit dt < 2 / omega_max.
template <int Dim>
class LinearModes {
 public:
  /// Throws Error(input) if the body has a body force (the modes describe free vibration only)
  /// or more than `max_dofs` free DOFs (dense O(n^3) work and O(n^2) memory), Error(numerics) if the
  /// scaled operator is not symmetric (non-reciprocal bonds) or the eigensolver fails.
  explicit LinearModes(const Body<Dim>& body, bool with_vectors = true, Eigen::Index max_dofs = 8000);

  /// omega_k^2 [1/s^2], ascending (rounding can leave the smallest slightly negative: clamped to 0).
  [[nodiscard]] const Eigen::VectorXd& omega_squared() const noexcept { return omega_squared_; }
  /// omega_max [rad/s].
  [[nodiscard]] double max_angular_frequency() const noexcept;
  /// The exact u(t) at `dofs` from u(0) = u0, u'(0) = v0. Fixed DOFs must start at rest at 0
  /// (they stay there). Throws Error(input) otherwise, or if the modes were computed without vectors.
  [[nodiscard]] ModalSolution solution(const Dofs& u0, const Dofs& v0, const std::vector<Eigen::Index>& dofs) const;

 private:
  std::vector<Eigen::Index> free_;  ///< free DOF of each row of the operator
  Eigen::VectorXd scale_;           ///< sqrt(V) of each free DOF
  Eigen::VectorXd omega_squared_;
  Eigen::MatrixXd vectors_;         ///< orthonormal eigenvectors of the scaled operator (columns)
  Eigen::Index dofs_ = 0;
};

}  // namespace pdmls
