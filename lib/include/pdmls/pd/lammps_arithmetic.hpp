#pragma once
/// @file
/// A body's bonds evaluated in LAMMPS peri/pmb's own arithmetic, on positions stepped as
/// LAMMPS's fix nve steps them: the experiment that shows which differences between pdmls and
/// LAMMPS come from integrating positions instead of displacements (lammps_compare
/// --arithmetic lammps). Not a model to run studies with: Body<3> is.

#include <functional>

#include "pdmls/pd/body.hpp"

namespace pdmls {

/// Force density at current positions x = X + u as pair_peri_pmb.cpp computes it: for each pair of
/// i's family (in pdmls's order), del = x_i - x_j, r = |del| summed in axis order; first the contact
/// term (r < d = min(0.9 r0, 1.35 dx): rk = (15 c V_j) ((r - d) / delta)), then the bond term
/// (dr = r - r0, zeroed below 2.2204e-16 m; rk = (c V_j) scale (dr / r0) with LAMMPS's
/// partial-volume expression), each added as f_i += del * -(rk / r). Fixed points and body forces
/// are ignored (LAMMPS applies them through fixes).
void lammps_forces(const Body<3>& body, const Dofs& x, Dofs& f);

/// `steps` steps of fix nve on positions from x = X + u0, v = 0: v += (dt/2 / rho) f; x += dt v;
/// f = lammps_forces(x); v += (dt/2 / rho) f. Calls observe(step, t, x - X, v) for step 0 and
/// after every step (x - X is exact: both are within a factor 2 of each other).
void integrate_positions_as_lammps(const Body<3>& body, const Dofs& u0, double dt, long steps,
                                   const std::function<void(long, double, const Dofs&, const Dofs&)>& observe);

}  // namespace pdmls
