#pragma once
/// @file
/// SUNDIALS CVODE for rho u'' = f(u): Adams (non-stiff, fixed-point iteration) at tight tolerances
/// for reference histories, BDF (Newton, banded direct solve of a banded Jacobian) for stiff systems.
///
/// Built as its own library target `pdmls_cvode` (links `pdmls` and SUNDIALS): the core library and
/// every program that does not integrate with CVODE stay free of SUNDIALS. This header does not
/// include SUNDIALS: the SUNDIALS objects (context, vectors, band matrix, linear and nonlinear
/// solvers, CVODE memory) are owned by RAII handles inside. Every SUNDIALS call is checked; a
/// failure throws pdmls::Error naming the SUNDIALS function, its return flag by name and number,
/// the time reached and CVODE's own message. Like the explicit integrators, this sees a model only
/// through its force function: nothing here knows about bonds or elements.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/SparseCore>

#include "pdmls/core/types.hpp"

namespace pdmls {

enum class CvodeMethod {
  adams,  ///< CV_ADAMS with SUNNonlinSol_FixedPoint: non-stiff, orders up to 12
  bdf,    ///< CV_BDF with Newton and a band LU of the user's banded Jacobian: stiff, orders up to 5
};
/// "adams" or "bdf".
[[nodiscard]] const char* to_string(CvodeMethod method) noexcept;
/// Throws Error(input) naming the bad name and the valid ones.
[[nodiscard]] CvodeMethod parse_cvode_method(std::string_view name);

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::adams;
  double rtol = 1e-10;               ///< relative tolerance (> 0)
  double atol_displacement = 1e-16;  ///< absolute tolerance on every displacement DOF [m] (>= 0)
  double atol_velocity = 1e-12;      ///< absolute tolerance on every velocity DOF [m/s] (>= 0)
  long max_steps = 100'000'000;      ///< internal steps allowed per advance() (CVodeSetMaxNumSteps)
  int max_order = 0;                 ///< 0: CVODE's default (12 Adams, 5 BDF)
  double max_step = 0.0;             ///< largest internal step [s]; 0: no limit
  /// BDF only (CVodeSetStabLimDet): detect the order-3-5 instability for eigenvalues near the
  /// imaginary axis (undamped stiff vibration) and reduce the order.
  bool stability_limit_detection = false;
};

/// CVODE's counters (CVodeGet*) after the last advance().
struct CvodeStats {
  long steps = 0;              ///< internal steps
  long rhs_evals = 0;          ///< right-hand side (force) evaluations by the integrator
  long jac_evals = 0;          ///< Jacobian evaluations (BDF)
  long lin_setups = 0;         ///< linear solver setups (band LU factorisations, BDF)
  long nonlin_iters = 0;       ///< nonlinear (fixed-point or Newton) iterations
  long nonlin_conv_fails = 0;  ///< nonlinear convergence failures
  long err_test_fails = 0;     ///< local error test failures
  int last_order = 0;          ///< method order of the last step
  double last_step = 0.0;      ///< size of the last internal step [s]
};

/// CVODE on the first-order form of rho u'' = f(u) with y = (u_0, v_0, u_1, v_1, ...): u and v
/// are interleaved per DOF so that a stiffness of bandwidth b (DOFs) gives a first-order Jacobian
/// of upper bandwidth max(1, 2b - 1) and lower bandwidth 2b + 1 (a SUNBandMatrix, factorised by a
/// LINPACK-style band LU with partial pivoting, as SUNLinSol_Band does).
class CvodeDynamics {
 public:
  /// f(u) [force density, so that rho u'' = f]; must fill f with dofs() entries.
  using Forces = std::function<void(const Dofs& u, Dofs& f)>;
  /// d f / d u at u (a sparse dofs() x dofs() matrix), for BDF's Jacobian.
  using Stiffness = std::function<Eigen::SparseMatrix<double>(const Dofs& u)>;

  /// Throws Error(input) for dofs <= 0, density <= 0, a non-positive or non-finite rtol, a negative
  /// atol, max_steps <= 0, a negative max_order or max_step, or BDF without a stiffness. The
  /// bandwidth of BDF's Jacobian is that of `stiffness(0)` (bonds can only break, never form).
  CvodeDynamics(Eigen::Index dofs, double density, Forces forces, const CvodeOptions& options,
                Stiffness stiffness = {});
  /// Any model with dofs(), density() and forces(u, f) (a Body, a FemBar, ...), held by
  /// reference: it must outlive this object.
  template <class Model>
  CvodeDynamics(const Model& model, const CvodeOptions& options, Stiffness stiffness = {})
      : CvodeDynamics(model.dofs(), model.density(), [&model](const Dofs& u, Dofs& f) { model.forces(u, f); },
                      options, std::move(stiffness)) {}
  ~CvodeDynamics();
  CvodeDynamics(CvodeDynamics&&) noexcept;
  CvodeDynamics& operator=(CvodeDynamics&&) noexcept;
  CvodeDynamics(const CvodeDynamics&) = delete;
  CvodeDynamics& operator=(const CvodeDynamics&) = delete;

  [[nodiscard]] Eigen::Index dofs() const noexcept;
  [[nodiscard]] const CvodeOptions& options() const noexcept;
  /// Bandwidth of the stiffness in DOFs (max |i - j| over its nonzeros); 0 for Adams.
  [[nodiscard]] Eigen::Index stiffness_bandwidth() const noexcept;

  /// Starts (or restarts) the integration at t0 from u(t0) = u0, u'(t0) = v0.
  void init(const Dofs& u0, const Dofs& v0, double t0 = 0.0);
  /// Integrates to t_out (> the current output time) and returns u(t_out), v(t_out) from CVODE's
  /// interpolant (CV_NORMAL). A failing call, or a force function that throws or returns a
  /// non-finite value, throws Error(numerics) naming the function, the flag and t.
  void advance(double t_out, Dofs& u, Dofs& v);

  /// init(u0, v0, 0), then u at `dofs` (columns) at t_k = k dt_out, k = 0..outputs (rows).
  [[nodiscard]] Eigen::MatrixXd history(const Dofs& u0, const Dofs& v0, double dt_out, long outputs,
                                        const std::vector<Eigen::Index>& dofs);

  [[nodiscard]] CvodeStats stats() const;
  /// CVodePrintAllStats: a table (csv = false) or one CSV line of name,value pairs.
  [[nodiscard]] std::string all_stats(bool csv = false) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pdmls
