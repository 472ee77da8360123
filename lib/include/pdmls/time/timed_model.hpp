#pragma once
/// @file
/// A model whose force evaluations are timed: what an explicit integrator pays per step,
/// measured inside a real run (wall clock and CPU time of every thread of the process).

#include <ctime>

#include "pdmls/core/timer.hpp"
#include "pdmls/time/explicit_dynamics.hpp"

namespace pdmls {

/// Forwards everything to `model`, timing only forces(). Not thread-safe (one integrator at a time).
template <DynamicModel Model>
struct TimedModel {
  const Model& model;
  mutable double wall = 0.0;  ///< wall-clock seconds spent in forces()
  mutable double cpu = 0.0;   ///< process CPU seconds spent in forces() (all threads)
  mutable long calls = 0;

  [[nodiscard]] Eigen::Index dofs() const { return model.dofs(); }
  [[nodiscard]] double density() const { return model.density(); }
  void forces(const Dofs& u, Dofs& f) const {
    const double w0 = wall_seconds(), c0 = process_cpu_seconds();
    model.forces(u, f);
    cpu += process_cpu_seconds() - c0;
    wall += wall_seconds() - w0;
    ++calls;
  }
  [[nodiscard]] double energy(const Dofs& u, const Dofs& v) const { return model.energy(u, v); }
  [[nodiscard]] double kinetic_energy(const Dofs& v) const { return model.kinetic_energy(v); }
  [[nodiscard]] double strain_energy(const Dofs& u) const { return model.strain_energy(u); }
  [[nodiscard]] double external_work(const Dofs& u) const { return model.external_work(u); }
  [[nodiscard]] double stable_time_step() const { return model.stable_time_step(); }
};

}  // namespace pdmls
