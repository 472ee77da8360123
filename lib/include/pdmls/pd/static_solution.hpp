#pragma once
/// @file
/// The static equilibrium F(u) + b = 0 of a body by Newton's method on the tangent
/// stiffness, each step a direct sparse (Cholesky) solve: the reference that relaxation methods (ADR)
/// are measured against.

#include <vector>

#include <Eigen/Core>

#include "pdmls/pd/body.hpp"

namespace pdmls {

/// The rigid-body modes of small displacements, as the columns of a (Dim n) x m matrix:
/// the Dim translations, then the Dim (Dim - 1) / 2 infinitesimal rotations about the
/// centroid, each column scaled to unit norm (the translations are orthogonal to each other
/// and to the rotations about the centroid).
template <int Dim>
[[nodiscard]] Eigen::MatrixXd rigid_body_modes(const Points<Dim>& points);

struct StaticOptions {
  int max_iterations = 10;  ///< Newton steps at most
  double tol = 1e-11;       ///< stop once ||F + b|| / ||b|| < tol (rounding floor ~1e-13 on the plate)
};

struct StaticSolution {
  Dofs u;
  int iterations = 0;        ///< Newton steps taken (each one sparse Cholesky solve)
  double residual = 0.0;     ///< ||F(u) + b|| / ||b|| of the returned u
  bool converged = false;    ///< residual < tol
  std::vector<double> residual_history;  ///< entry k: residual after k Newton steps
  int rigid_modes = 0;       ///< modes removed by the constraint (0 when fixed points hold the body)
  /// Largest |R^T V b| / ||V b|| over the modes: how far the load is from self-equilibrated
  /// (a free body has a static solution only if this is at rounding level).
  double load_imbalance = 0.0;
  /// ||s C C^T u|| / ||V b||: the force the constraint applies (0 when it only removes rigid motion).
  double constraint_force = 0.0;
  /// ||R^T u|| / ||u||: the whole-body rigid motion left in u (0 for a symmetric problem).
  double rigid_content = 0.0;
};

/// Solves F(u) + b = 0 (forces() of the body, body force included) from u = 0 by Newton's
/// method: K(u) du = F(u) + b with K = -d forces / du (pd/stiffness.hpp), each step a sparse
/// Cholesky solve of the tangent at the current u (a tangent frozen at u = 0 was tried: on the
/// plate its residual rose again after two steps). The equations are
/// multiplied by the point volumes V_i (force balance per point), which makes K symmetric.
///
/// A body with fixed points is held by them (their DOFs stay 0). A free body (no fixed point)
/// has the rigid-body modes R of rigid_body_modes() in the null space of K. They are removed
/// by the constraint C^T u = 0, C the rows of R at the points within one horizon of the
/// centroid (zero mean translation of that patch and zero mean rotation about the centroid),
/// imposed by adding s C C^T to V K (s = the mean diagonal of V K): C is local, so the matrix
/// stays sparse and positive definite. The penalty is exact, not an approximation: if the
/// volume-weighted load is self-equilibrated (R^T V b = 0), projecting the linear equations
/// on R gives (C^T R)^T s C^T u = 0, so C^T u = 0, the penalty force s C C^T u vanishes
/// (`constraint_force` reports it) and u solves the unconstrained equations. Any such
/// constraint changes no strain, only which of the solutions differing by a rigid motion is
/// returned; for a body and load symmetric about the centroid (the paper's plate) it is the
/// one with R^T u = 0 (`rigid_content` reports it). A free body whose load is not
/// self-equilibrated (load_imbalance > 1e-9) is an Error(input): it has no static solution.
///
/// Throws Error(input) for bad options or a zero load, Error(numerics) if the Cholesky
/// factorisation fails (a mechanism: a point or a part not held by any bond).
template <int Dim>
[[nodiscard]] StaticSolution solve_static(const Body<Dim>& body, const StaticOptions& options = {});

}  // namespace pdmls
