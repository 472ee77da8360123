#pragma once
/// @file
/// A fit at one point written as weights on nodal values. Every fit here is linear in the values,
/// so one set of weights serves a whole time history (a dot product per step) and can be applied
/// to any nodal field on the same nodes (PD, FEM, analytic): what the error budget relies on.

#include <vector>

#include <Eigen/Core>

#include "pdmls/core/types.hpp"
#include "pdmls/fit/least_squares.hpp"
#include "pdmls/fit/mls.hpp"
#include "pdmls/fit/status.hpp"

namespace pdmls {

/// u^h(x) = sum_k weight[k] u[node[k]].
struct NodalWeights {
  std::vector<int> node;   ///< node indices
  Eigen::VectorXd weight;  ///< one per node; empty when status != ok
  long nodes = 0;          ///< nodes used (with nonzero weight, for MLS)
  double condition = 1.0;  ///< of the matrix the fit solved (1 for the nearest node)
  FitStatus status = FitStatus::ok;
};

/// The nearest node (the lowest index on a tie). Throws Error(input) for an empty node set.
template <int Dim>
[[nodiscard]] NodalWeights nearest_node_weights(const Points<Dim>& nodes, const Vec<Dim>& x);

/// MLS shape functions at x; never throws for numerical trouble (see `status`).
template <int Dim>
[[nodiscard]] NodalWeights mls_weights(const Mls<Dim>& mls, const Vec<Dim>& x);

/// Indices of the nodes with |x_j - x| <= radius (all of them for radius = +inf), ascending.
template <int Dim>
[[nodiscard]] std::vector<int> window_nodes(const Points<Dim>& nodes, const Vec<Dim>& x, double radius);

/// Least squares of `degree` over the nodes `window` (e.g. from window_nodes), evaluated at x.
/// Throws Error(input) as LeastSquaresFit does (fewer nodes than terms, ...); an ill-conditioned
/// or singular fit is returned with its status and no weights.
template <int Dim>
[[nodiscard]] NodalWeights least_squares_weights(const Points<Dim>& nodes, const std::vector<int>& window,
                                                 const Vec<Dim>& x, int degree, LsSolver solver);

}  // namespace pdmls
