#pragma once
/// @file
/// Moving least squares (paper Eqs. 18-26) with the basis shifted to the query point and
/// scaled by the support radius, shape functions with diagnostics, and leave-one-out residuals.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "pdmls/core/types.hpp"
#include "pdmls/fit/basis.hpp"
#include "pdmls/fit/status.hpp"
#include "pdmls/fit/weight.hpp"
#include "pdmls/geometry/kd_tree.hpp"

namespace pdmls {

struct MlsOptions {
  int degree = 1;           ///< basis degree k (1 linear, 2 quadratic, 3 cubic; 0 allowed)
  Weight weight{};          ///< weight function of d = |x_i - x| / radius
  double radius = 0.0;      ///< support radius R (absolute length, > 0)
  double max_condition = 1e12;  ///< a moment matrix with a larger condition number is ill_conditioned
  bool gradients = false;   ///< also compute (diffuse) first derivatives of the shape functions
};

/// Shape functions at one query point: u^h(x) = sum_k phi[k] u[index[k]].
template <int Dim>
struct ShapeFunctions {
  std::vector<int> index;  ///< node indices in the support (|x_i - x| <= R), ascending
  Eigen::VectorXd phi;     ///< Phi_i(x) for each index
  /// d Phi_i / dx_d (diffuse derivative: gradient of the local polynomial at x);
  /// rows follow `index`; empty unless MlsOptions::gradients.
  Eigen::Matrix<double, Eigen::Dynamic, Dim> grad;
  int neighbours = 0;       ///< nodes with nonzero weight
  double condition = 0.0;   ///< condition number (2-norm, or a cheap 1-norm estimate) of the scaled moment matrix
  FitStatus status = FitStatus::ok;

  /// sum_k phi[k] values[index[k]]. Precondition: status == ok.
  [[nodiscard]] double value(const Eigen::VectorXd& values) const;
  /// sum_k grad(k, :) values[index[k]]. Precondition: status == ok and gradients computed.
  [[nodiscard]] Vec<Dim> gradient(const Eigen::VectorXd& values) const;
};

/// MLS over a fixed node set. The basis is p((x_i - x) / R), so the moment matrix
/// A = P^T W P stays well conditioned whatever the node spacing and however far the nodes
/// are from the origin; it is factorised by Cholesky, with a rank-revealing fallback
/// (SVD) when Cholesky fails or the estimated condition number is large.
template <int Dim>
class Mls {
 public:
  /// Throws Error(input) for an empty node set, a non-positive radius or degree < 0.
  Mls(Points<Dim> nodes, const MlsOptions& options);

  [[nodiscard]] const Points<Dim>& nodes() const noexcept { return tree_.points(); }
  [[nodiscard]] const MlsOptions& options() const noexcept { return options_; }
  [[nodiscard]] const PolynomialBasis<Dim>& basis() const noexcept { return basis_; }

  /// Shape functions at x into `out` (buffers reused: no allocation once warm).
  /// Never throws for numerical trouble: it sets `out.status` (phi is then unspecified).
  void shape_functions(const Vec<Dim>& x, ShapeFunctions<Dim>& out) const;

  /// As above, but throws Error(numerics) naming x, the status, the neighbour count and
  /// the condition number when the status is not ok.
  [[nodiscard]] ShapeFunctions<Dim> shape_functions(const Vec<Dim>& x) const;

 private:
  KdTree<Dim> tree_;
  MlsOptions options_;
  PolynomialBasis<Dim> basis_;
};

/// Leave-one-out residuals at the nodes, from the exact closed form
/// r_i = (y_i - yhat_i) / (1 - Phi_i(x_i)) (no refits).
struct LeaveOneOut {
  Eigen::VectorXd residual;   ///< r_i per node (valid only where the node's fit is ok)
  double rms = 0.0;           ///< RMS of the residuals
  FitStatus status = FitStatus::ok;  ///< worst status met; singular also when 1 - Phi_i(x_i) ~ 0
  int worst_node = -1;        ///< a node where status != ok (-1 if none)
};
template <int Dim>
[[nodiscard]] LeaveOneOut leave_one_out(const Mls<Dim>& mls, const Eigen::VectorXd& values);

}  // namespace pdmls
