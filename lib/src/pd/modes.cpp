#include "pdmls/pd/modes.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/stiffness.hpp"

namespace pdmls {

Eigen::VectorXd ModalSolution::at(double t) const {
  Eigen::VectorXd q(omega_.size());
  for (Eigen::Index k = 0; k < omega_.size(); ++k) {
    const double w = omega_[k];
    q[k] = a_[k] * std::cos(w * t) + b_[k] * (w > 0.0 ? std::sin(w * t) / w : t);
  }
  return shapes_ * q;
}

template <int Dim>
LinearModes<Dim>::LinearModes(const Body<Dim>& body, bool with_vectors, Eigen::Index max_dofs)
    : dofs_(body.dofs()) {
  require(body.body_force().isZero(0.0), "LinearModes: the body has a body force; the modes describe free vibration");
  std::vector<Eigen::Index> index(static_cast<std::size_t>(body.dofs()), -1);
  for (int i = 0; i < body.size(); ++i)
    if (!body.is_fixed(i))
      for (int d = 0; d < Dim; ++d) {
        index[static_cast<std::size_t>(Dim * i + d)] = static_cast<Eigen::Index>(free_.size());
        free_.push_back(Dim * i + d);
      }
  const auto n = static_cast<Eigen::Index>(free_.size());
  require(n > 0, "LinearModes: every point is fixed");
  require(n <= max_dofs, "LinearModes: {} free DOFs exceed the dense limit of {} (O(n^3) eigendecomposition)", n,
          max_dofs);
  scale_.resize(n);
  for (Eigen::Index r = 0; r < n; ++r) scale_[r] = std::sqrt(body.volumes()[static_cast<std::size_t>(free_[r] / Dim)]);
  const Eigen::SparseMatrix<double> K = linear_stiffness(body);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      const Eigen::Index r = index[static_cast<std::size_t>(it.row())], q = index[static_cast<std::size_t>(it.col())];
      if (r >= 0 && q >= 0) A(r, q) = -it.value() / body.density() * scale_[r] / scale_[q];
    }
  const double asym = (A - A.transpose()).cwiseAbs().maxCoeff(), size = A.cwiseAbs().maxCoeff();
  if (asym > 1e-12 * size)
    fail_numerics("LinearModes: the scaled stiffness is not symmetric (|A - A^T| = {:.3g} of {:.3g}): bonds are not "
                  "reciprocal",
                  asym, size);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      A, with_vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) fail_numerics("LinearModes: the symmetric eigensolver did not converge ({} DOFs)", n);
  omega_squared_ = eig.eigenvalues().cwiseMax(0.0);
  if (with_vectors) vectors_ = eig.eigenvectors();
}

template <int Dim>
double LinearModes<Dim>::max_angular_frequency() const noexcept {
  return std::sqrt(omega_squared_[omega_squared_.size() - 1]);
}

template <int Dim>
ModalSolution LinearModes<Dim>::solution(const Dofs& u0, const Dofs& v0, const std::vector<Eigen::Index>& dofs) const {
  require(vectors_.size() > 0, "LinearModes::solution: the modes were computed without eigenvectors");
  require(u0.size() == dofs_ && v0.size() == dofs_, "LinearModes::solution: u0 has {} and v0 {} entries for {} DOFs",
          u0.size(), v0.size(), dofs_);
  const auto n = static_cast<Eigen::Index>(free_.size());
  std::vector<Eigen::Index> row(static_cast<std::size_t>(dofs_), -1);
  for (Eigen::Index r = 0; r < n; ++r) row[static_cast<std::size_t>(free_[r])] = r;
  for (Eigen::Index k = 0; k < dofs_; ++k)
    if (row[static_cast<std::size_t>(k)] < 0)
      require(u0[k] == 0.0 && v0[k] == 0.0, "LinearModes::solution: fixed DOF {} must start at rest at 0", k);
  Eigen::VectorXd qu(n), qv(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    qu[r] = scale_[r] * u0[free_[r]];
    qv[r] = scale_[r] * v0[free_[r]];
  }
  Eigen::MatrixXd shapes = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(dofs.size()), n);
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    require(dofs[k] >= 0 && dofs[k] < dofs_, "LinearModes::solution: DOF {} outside [0, {})", dofs[k], dofs_);
    const Eigen::Index r = row[static_cast<std::size_t>(dofs[k])];
    if (r >= 0) shapes.row(static_cast<Eigen::Index>(k)) = vectors_.row(r) / scale_[r];
  }
  return {std::move(shapes), omega_squared_.cwiseSqrt(), vectors_.transpose() * qu, vectors_.transpose() * qv};
}

template class LinearModes<1>;
template class LinearModes<2>;
template class LinearModes<3>;

}  // namespace pdmls
