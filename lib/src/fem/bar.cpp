#include "pdmls/fem/bar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pdmls/core/error.hpp"

namespace pdmls {

const char* to_string(FemMass mass) noexcept { return mass == FemMass::lumped ? "lumped" : "consistent"; }

FemMass parse_fem_mass(std::string_view name) {
  if (name == "lumped") return FemMass::lumped;
  if (name == "consistent") return FemMass::consistent;
  fail_input("unknown FEM mass '{}': valid are lumped, consistent", name);
}

FemBar::FemBar(const FemBarSetup& s)
    : nodes_(s.nodes), fixed_(s.fixed), youngs_modulus_(s.youngs_modulus), density_(s.density), area_(s.area),
      mass_(s.mass) {
  const auto n = static_cast<Eigen::Index>(nodes_.size());
  require(n >= 2, "FemBar: need at least two nodes, got {}", n);
  require(fixed_.empty() || fixed_.size() == nodes_.size(), "FemBar: fixed mask has {} entries for {} nodes",
          fixed_.size(), nodes_.size());
  require(youngs_modulus_ > 0.0, "FemBar: Young's modulus must be positive, got {}", youngs_modulus_);
  require(density_ > 0.0, "FemBar: density must be positive, got {}", density_);
  require(area_ > 0.0, "FemBar: area must be positive, got {}", area_);
  for (Eigen::Index i = 0; i < n; ++i) {
    require(std::isfinite(nodes_[i]), "FemBar: node {} is not finite", i);
    require(i == 0 || nodes_[i] > nodes_[i - 1], "FemBar: nodes must be strictly ascending, node {} at {} m after {} m",
            i, nodes_[i], i > 0 ? nodes_[i - 1] : 0.0);
  }
  std::vector<Eigen::Triplet<double>> k, m;
  for (Eigen::Index e = 0; e + 1 < n; ++e) {
    const double h = nodes_[e + 1] - nodes_[e], ke = youngs_modulus_ * area_ / h, me = density_ * area_ * h;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        k.emplace_back(e + a, e + b, a == b ? ke : -ke);
        if (mass_ == FemMass::consistent)
          m.emplace_back(e + a, e + b, me * (a == b ? 2.0 : 1.0) / 6.0);
        else if (a == b)
          m.emplace_back(e + a, e + a, me / 2.0);
      }
  }
  stiffness_.resize(n, n);
  stiffness_.setFromTriplets(k.begin(), k.end());
  mass_matrix_.resize(n, n);
  mass_matrix_.setFromTriplets(m.begin(), m.end());
  std::vector<Eigen::Index> index(static_cast<std::size_t>(n), -1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_fixed(static_cast<int>(i))) {
      index[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(free_.size());
      free_.push_back(i);
    }
  require(!free_.empty(), "FemBar: every node is fixed");
  std::vector<Eigen::Triplet<double>> mf;
  for (Eigen::Index c = 0; c < mass_matrix_.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(mass_matrix_, c); it; ++it) {
      const Eigen::Index r = index[static_cast<std::size_t>(it.row())], q = index[static_cast<std::size_t>(it.col())];
      if (r >= 0 && q >= 0) mf.emplace_back(r, q, it.value());
    }
  const auto nf = static_cast<Eigen::Index>(free_.size());
  free_mass_.resize(nf, nf);
  free_mass_.setFromTriplets(mf.begin(), mf.end());
  if (mass_ == FemMass::consistent) {
    free_mass_solver_.compute(free_mass_);
    if (free_mass_solver_.info() != Eigen::Success) fail_numerics("FemBar: the consistent mass matrix is not positive definite");
  }
}

void FemBar::forces(const Dofs& u, Dofs& f) const {
  require(u.size() == dofs(), "FemBar::forces: displacement has {} entries, the bar {} nodes", u.size(), dofs());
  const Eigen::VectorXd ku = stiffness_ * u;
  const auto nf = static_cast<Eigen::Index>(free_.size());
  Eigen::VectorXd rhs(nf);
  for (Eigen::Index r = 0; r < nf; ++r) rhs[r] = -density_ * ku[free_[r]];
  const Eigen::VectorXd a =
      mass_ == FemMass::consistent ? Eigen::VectorXd(free_mass_solver_.solve(rhs)) : Eigen::VectorXd(rhs.cwiseQuotient(free_mass_.diagonal()));
  f = Dofs::Zero(dofs());
  for (Eigen::Index r = 0; r < nf; ++r) f[free_[r]] = a[r];
}

Eigen::SparseMatrix<double> FemBar::force_jacobian() const {
  require(mass_ == FemMass::lumped,
          "FemBar::force_jacobian: with the consistent mass d f / d u = -rho M^-1 K is dense; use the lumped mass or "
          "an integrator that needs no Jacobian (Adams)");
  std::vector<Eigen::Triplet<double>> t;
  const Eigen::VectorXd m = mass_matrix_.diagonal();
  for (Eigen::Index c = 0; c < stiffness_.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(stiffness_, c); it; ++it)
      if (!is_fixed(static_cast<int>(it.row()))) t.emplace_back(it.row(), it.col(), -density_ * it.value() / m[it.row()]);
  Eigen::SparseMatrix<double> J(dofs(), dofs());
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

double FemBar::kinetic_energy(const Dofs& v) const {
  require(v.size() == dofs(), "FemBar::kinetic_energy: velocity has {} entries, the bar {} nodes", v.size(), dofs());
  return 0.5 * v.dot(mass_matrix_ * v);
}

double FemBar::strain_energy(const Dofs& u) const {
  require(u.size() == dofs(), "FemBar::strain_energy: displacement has {} entries, the bar {} nodes", u.size(), dofs());
  return 0.5 * u.dot(stiffness_ * u);
}

double FemBar::stable_time_step() const {
  const double c = std::sqrt(youngs_modulus_ / density_);
  double h = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e + 1 < nodes_.size(); ++e) h = std::min(h, nodes_[e + 1] - nodes_[e]);
  return (mass_ == FemMass::consistent ? h / std::sqrt(3.0) : h) / c;
}

}  // namespace pdmls
