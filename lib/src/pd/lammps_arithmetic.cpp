#include "pdmls/pd/lammps_arithmetic.hpp"

#include <algorithm>
#include <cmath>

#include "pdmls/core/error.hpp"

namespace pdmls {

void lammps_forces(const Body<3>& body, const Dofs& x, Dofs& f) {
  require(x.size() == body.dofs(), "lammps_forces: {} positions for {} DOFs", x.size(), body.dofs());
  const double c = body.micromodulus(), delta = body.horizon(), lc = body.spacing(), half_lc = 0.5 * lc;
  f.setZero(body.dofs());
  for (int i = 0; i < body.size(); ++i)
    for (const bool bond_pass : {false, true})
      for (std::int64_t b = body.bond_begin(i); b < body.bond_begin(i + 1); ++b) {
        const int j = body.neighbour(b);
        const double vj = body.volumes()[j], r0 = body.bond_length(b);
        const double del[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
        const double r = std::sqrt(del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
        double rk = 0.0;
        if (bond_pass) {
          if (!body.bond_intact(b)) continue;
          double dr = r - r0;
          if (std::fabs(dr) < 2.2204e-016) dr = 0.0;
          const double scale = std::fabs(r0 - delta) <= half_lc
                                   ? (-1.0 / (2 * half_lc)) * r0 + (1.0 + ((delta - half_lc) / (2 * half_lc)))
                                   : 1.0;
          rk = (c * vj) * scale * (dr / r0);
        } else {
          const double d = std::min(0.9 * r0, 1.35 * lc);
          if (!body.has_contact() || !(r < d)) continue;
          rk = (15.0 * c * vj) * ((r - d) / delta);
        }
        const double fpair = r > 0.0 ? -(rk / r) : 0.0;
        for (int k = 0; k < 3; ++k) f[3 * i + k] += del[k] * fpair;
      }
}

void integrate_positions_as_lammps(const Body<3>& body, const Dofs& u0, double dt, long steps,
                                   const std::function<void(long, double, const Dofs&, const Dofs&)>& observe) {
  require(u0.size() == body.dofs(), "integrate_positions_as_lammps: {} displacements for {} DOFs", u0.size(),
          body.dofs());
  Dofs X(body.dofs()), v = Dofs::Zero(body.dofs()), f;
  for (int i = 0; i < body.size(); ++i) X.segment<3>(3 * i) = body.points()[i];
  Dofs x = X + u0;
  const double dtfm = (0.5 * dt) / body.density();  // fix nve: dtf = 0.5 dt ftm2v (1 in SI), dtfm = dtf / rmass
  lammps_forces(body, x, f);
  observe(0, 0.0, x - X, v);
  for (long step = 1; step <= steps; ++step) {
    v += dtfm * f;
    x += dt * v;
    lammps_forces(body, x, f);
    v += dtfm * f;
    observe(step, static_cast<double>(step) * dt, x - X, v);
  }
}

}  // namespace pdmls
