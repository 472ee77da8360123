#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/modes.hpp"
#include "pdmls/scenes/rod.hpp"
#include "pdmls/time/explicit_dynamics.hpp"

namespace pdmls {
namespace {

RodScene small_rod() {
  RodScene r;
  r.points = 60;
  return r;
}

TEST(LinearModes, OneBondToAFixedPointIsAHarmonicOscillator) {
  BodySetup<1> s;
  s.points = {Vec<1>(0.0), Vec<1>(1.0)};
  s.volumes = {1.0, 2.0};
  s.spacing = 1.0;
  s.horizon = 1.5;
  s.micromodulus = 3.0;
  s.density = 4.0;
  s.partial_volume = false;
  s.surface_correction = false;
  s.fixed = {1, 0};
  const Body<1> body(s);
  const LinearModes<1> modes(body);
  const double k = 3.0 * 1.0 / 1.0;  // c V_j / |xi|, V_j = volume of the fixed partner
  ASSERT_EQ(modes.omega_squared().size(), 1);
  EXPECT_NEAR(modes.omega_squared()[0], k / 4.0, 1e-14);
  const ModalSolution sol = modes.solution(Eigen::Vector2d(0.0, 0.1), Eigen::Vector2d(0.0, 0.2), {1});
  const double w = std::sqrt(k / 4.0), t = 2.5;
  EXPECT_NEAR(sol.at(t)[0], 0.1 * std::cos(w * t) + 0.2 * std::sin(w * t) / w, 1e-14);
}

TEST(LinearModes, TheRodSolutionStartsAtTheInitialStateAndMatchesVerletAsDtShrinks) {
  const RodScene rod = small_rod();
  const Body<1> body = rod.body();
  const LinearModes<1> modes(body);
  const Dofs u0 = rod.initial_displacement(), v0 = Dofs::Zero(body.dofs());
  std::vector<Eigen::Index> all(static_cast<std::size_t>(body.dofs()));
  for (Eigen::Index k = 0; k < body.dofs(); ++k) all[static_cast<std::size_t>(k)] = k;
  const ModalSolution sol = modes.solution(u0, v0, all);
  EXPECT_LT((sol.at(0.0) - u0).cwiseAbs().maxCoeff(), 1e-15);
  const double dt_crit = body.stable_time_step(), t_end = 400 * dt_crit;
  auto verlet_error = [&](long steps) {
    Dofs u = u0, v = v0;
    DynamicsOptions o;
    o.dt = t_end / static_cast<double>(steps);
    o.steps = steps;
    integrate(body, u, v, o, [](long, double, const Dofs&, const Dofs&) {});
    return (u - sol.at(t_end)).cwiseAbs().maxCoeff();
  };
  const double coarse = verlet_error(4000), fine = verlet_error(8000);
  EXPECT_NEAR(coarse / fine, 4.0, 0.1);  // second order against the exact semi-discrete solution
  EXPECT_LT(fine, 1e-3 * rod.initial_strain * rod.length());
}

TEST(LinearModes, OmegaMaxIsVerletsExactStabilityLimit) {
  const RodScene rod = small_rod();
  const Body<1> body = rod.body();
  const double limit = 2.0 / LinearModes<1>(body, false).max_angular_frequency();
  EXPECT_GT(limit, body.stable_time_step());  // Silling-Askari's bound is conservative
  auto run = [&](double dt) {
    Dofs u = rod.initial_displacement(), v = Dofs::Zero(body.dofs());
    DynamicsOptions o;
    o.dt = dt;
    o.steps = 20000;
    o.allow_unstable = true;
    integrate(body, u, v, o, [](long, double, const Dofs&, const Dofs&) {});
  };
  EXPECT_NO_THROW(run(0.999 * limit));
  EXPECT_THROW(run(1.01 * limit), Error);
}

TEST(LinearModes, RefusesWhatItCannotDescribe) {
  Body<1> body = small_rod().body();
  EXPECT_THROW(LinearModes<1>(body, true, 10), Error);  // too many DOFs for the given limit
  const LinearModes<1> no_vectors(body, false);
  EXPECT_THROW((void)no_vectors.solution(Dofs::Zero(body.dofs()), Dofs::Zero(body.dofs()), {5}), Error);
  const LinearModes<1> modes(body);
  Dofs u0 = Dofs::Zero(body.dofs());
  u0[0] = 1e-3;  // a fixed point that does not start at 0
  EXPECT_THROW((void)modes.solution(u0, Dofs::Zero(body.dofs()), {5}), Error);
  body.set_body_force(5, Vec<1>(1.0));
  EXPECT_THROW(LinearModes<1>{body}, Error);
}

}  // namespace
}  // namespace pdmls
