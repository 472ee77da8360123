#pragma once
/// @file
/// Adaptive dynamic relaxation (Kilic & Madenci 2010, as coded in Madenci & Oterkus 2014):
/// a static solution of F(u) + b = 0 as the steady state of damped fictitious dynamics.

#include <cmath>
#include <concepts>
#include <vector>

#include "pdmls/core/error.hpp"
#include "pdmls/core/types.hpp"

namespace pdmls {

/// What ADR needs from a model: total force density (internal + body) and the load.
template <class M>
concept StaticModel = requires(const M& m, const Dofs& u, Dofs& f) {
  { m.dofs() } -> std::convertible_to<Eigen::Index>;
  m.forces(u, f);
  { m.body_force() } -> std::convertible_to<const Dofs&>;
};

struct AdrOptions {
  long max_steps = 3000;  ///< the paper's 3000
  double tol = 0.0;       ///< stop once ||F + b|| / ||b|| < tol (0: run all max_steps)
  double dt = 1.0;        ///< fictitious time step
  double mass = 0.0;      ///< fictitious diagonal mass lambda (same for every DOF), > 0
};

struct AdrResult {
  long steps = 0;         ///< updates made (max_steps, or fewer if tol was met)
  double residual = 0.0;  ///< ||F + b|| / ||b|| of the returned u
  bool converged = false; ///< residual < tol (false when tol = 0)
  std::vector<double> residual_history;  ///< entry k: residual of u after k updates (k = 0..steps)
};

/// Relaxes u in place. Each step: F = forces(u); the damping cn = 2 sqrt(u^T K u / u^T u)
/// with the local stiffness K_ii = -(F_i - Fold_i) / (lambda dt vhalf_old_i) (only where
/// vhalf_old_i != 0), cn = 0 if the ratio is not positive, 1.9 if cn > 2; then the first step
/// vhalf = dt F / (2 lambda), later vhalf = ((2 - cn dt) vhalf_old + 2 dt F / lambda) / (2 + cn dt),
/// and u += dt vhalf. All sums run sequentially in DOF order, so the result does not depend on
/// the number of threads. `observe(k, u, residual)` is called for the initial u (k = 0) and
/// after each update k, with the residual of that u (so max_steps updates cost max_steps + 1
/// force evaluations).
/// Throws Error(input) for bad options or a zero load, Error(numerics) on a non-finite residual.
template <StaticModel Model, class Observer>
AdrResult relax(const Model& model, Dofs& u, const AdrOptions& opt, Observer&& observe) {
  const Eigen::Index n = model.dofs();
  require(u.size() == n, "relax: u has {} entries, the model {} DOFs", u.size(), n);
  require(opt.max_steps > 0, "relax: max_steps must be positive, got {}", opt.max_steps);
  require(opt.tol >= 0.0 && std::isfinite(opt.tol), "relax: tol must be >= 0, got {}", opt.tol);
  require(opt.dt > 0.0, "relax: dt must be positive, got {}", opt.dt);
  require(opt.mass > 0.0, "relax: fictitious mass must be positive, got {}", opt.mass);
  const double load = model.body_force().norm();
  require(load > 0.0, "relax: the load (body force) is zero; nothing to relax towards");

  const double dt = opt.dt, lambda = opt.mass;
  Dofs f(n), f_old = Dofs::Zero(n), vhalf = Dofs::Zero(n), vhalf_old = Dofs::Zero(n);
  AdrResult result;
  result.residual_history.reserve(static_cast<std::size_t>(opt.max_steps) + 1);
  for (long step = 0;; ++step) {
    model.forces(u, f);  // F + b at the u reached after `step` updates
    double f2 = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) f2 += f[k] * f[k];
    result.residual = std::sqrt(f2) / load;
    if (!std::isfinite(result.residual))
      fail_numerics("relax: residual is not finite after {} steps (mass lambda = {:.6g}, dt = {})", step, lambda,
                    dt);
    result.residual_history.push_back(result.residual);
    observe(step, static_cast<const Dofs&>(u), result.residual);
    if (opt.tol > 0.0 && result.residual < opt.tol) {
      result.converged = true;
      break;
    }
    if (step == opt.max_steps) break;

    if (step == 0) {
      vhalf = (dt / (2.0 * lambda)) * f;
    } else {
      double num = 0.0, den = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        if (vhalf_old[k] != 0.0) num -= u[k] * u[k] * (f[k] - f_old[k]) / (lambda * dt * vhalf_old[k]);
        den += u[k] * u[k];
      }
      double cn = 0.0;
      if (den != 0.0 && num / den > 0.0) cn = 2.0 * std::sqrt(num / den);
      if (cn > 2.0) cn = 1.9;
      vhalf = ((2.0 - cn * dt) * vhalf_old + (2.0 * dt / lambda) * f) / (2.0 + cn * dt);
    }
    u += dt * vhalf;
    vhalf_old = vhalf;
    f_old = f;
    result.steps = step + 1;
  }
  return result;
}

}  // namespace pdmls
