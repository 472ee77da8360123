#pragma once
/// @file
/// Linear finite elements for the classical (local) wave equation rho u_tt = E u_xx of a bar: the
/// classical discretisation the PD rod is compared with (the role ANSYS plays in the paper's Fig. 5).

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "pdmls/core/linear_system.hpp"
#include "pdmls/core/types.hpp"

namespace pdmls {

enum class FemMass {
  lumped,      ///< row-sum (diagonal) mass: rho A h_e / 2 to each node of an element
  consistent,  ///< rho A h_e / 6 [[2, 1], [1, 2]] per element
};
/// "lumped" or "consistent".
[[nodiscard]] const char* to_string(FemMass mass) noexcept;
/// Throws Error(input) naming the bad name and the valid ones.
[[nodiscard]] FemMass parse_fem_mass(std::string_view name);

struct FemBarSetup {
  std::vector<double> nodes;        ///< node positions, strictly ascending [m]
  std::vector<std::uint8_t> fixed;  ///< 1 = node held at its initial state; empty = none
  double youngs_modulus = 0.0;      ///< E [Pa]
  double density = 0.0;             ///< rho [kg/m^3]
  double area = 1.0;                ///< cross-section A [m^2] (cancels from the dynamics; scales the energies)
  FemMass mass = FemMass::lumped;
};

/// M u'' = -K u on the free nodes (two-node linear elements, K_e = E A / h_e [[1, -1], [-1, 1]]).
/// Presented to the integrators like a PD body: `forces(u, f)` returns f = rho u'' = -rho M^-1 K u
/// (0 at fixed nodes), so velocity Verlet, semi-implicit Euler and CVODE take it unchanged.
class FemBar {
 public:
  /// Throws Error(input) for fewer than two nodes, nodes not strictly ascending or not finite, a
  /// fixed mask of the wrong size, E, rho or A not positive, or every node fixed.
  explicit FemBar(const FemBarSetup& setup);

  [[nodiscard]] Eigen::Index dofs() const noexcept { return static_cast<Eigen::Index>(nodes_.size()); }
  [[nodiscard]] double density() const noexcept { return density_; }
  [[nodiscard]] FemMass mass() const noexcept { return mass_; }
  [[nodiscard]] const std::vector<double>& nodes() const noexcept { return nodes_; }
  [[nodiscard]] bool is_fixed(int i) const noexcept { return !fixed_.empty() && fixed_[i] != 0; }

  /// f = -rho M^-1 K u on the free nodes, 0 on the fixed ones.
  void forces(const Dofs& u, Dofs& f) const;
  /// d forces / d u = -rho M^-1 K (free rows; fixed rows 0). Lumped mass only: with the consistent
  /// mass it is dense, and this throws Error(input).
  [[nodiscard]] Eigen::SparseMatrix<double> force_jacobian() const;

  /// M u'' + K u = 0 with the free nodes (for the exact modal solution).
  [[nodiscard]] LinearSystem linear_system() const { return {stiffness_, mass_matrix_, free_}; }

  /// 1/2 v^T M v [J].
  [[nodiscard]] double kinetic_energy(const Dofs& v) const;
  /// 1/2 u^T K u [J].
  [[nodiscard]] double strain_energy(const Dofs& u) const;
  /// No loads: 0.
  [[nodiscard]] double external_work(const Dofs&) const noexcept { return 0.0; }
  [[nodiscard]] double energy(const Dofs& u, const Dofs& v) const { return kinetic_energy(v) + strain_energy(u); }
  /// Irons' element bound, min over elements of 2 / omega_e: h_e / c (lumped), h_e / (sqrt(3) c)
  /// (consistent), c = sqrt(E / rho). The whole mesh's limit 2 / omega_max is never smaller.
  [[nodiscard]] double stable_time_step() const;

 private:
  std::vector<double> nodes_;
  std::vector<std::uint8_t> fixed_;
  double youngs_modulus_, density_, area_;
  FemMass mass_;
  Eigen::SparseMatrix<double> stiffness_, mass_matrix_;  ///< K and M on all nodes
  std::vector<Eigen::Index> free_;                       ///< free node indices
  Eigen::SparseMatrix<double> free_mass_;                ///< M restricted to the free nodes
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> free_mass_solver_;  ///< consistent mass only
};

}  // namespace pdmls
