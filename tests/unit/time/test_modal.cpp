#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/stiffness.hpp"
#include "pdmls/scenes/rod.hpp"
#include "pdmls/time/explicit_dynamics.hpp"
#include "pdmls/time/modal.hpp"

namespace pdmls {
namespace {

RodScene small_rod() {
  RodScene r;
  r.points = 60;
  return r;
}

std::vector<Eigen::Index> all_dofs(Eigen::Index n) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) all[static_cast<std::size_t>(k)] = k;
  return all;
}

TEST(ModalDynamics, OneBondToAFixedPointIsAHarmonicOscillator) {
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
  const ModalDynamics modes(linear_system(Body<1>(s)));
  const double k = 3.0 * 1.0 / 1.0;  // c V_j / |xi| with V_j the volume of the fixed partner
  ASSERT_EQ(modes.omega_squared().size(), 1);
  EXPECT_NEAR(modes.omega_squared()[0], k / 4.0, 1e-14);
  const ModalSolution sol = modes.solution(Eigen::Vector2d(0.0, 0.1), Eigen::Vector2d(0.0, 0.2), {1});
  const double w = std::sqrt(k / 4.0), t = 2.5;
  EXPECT_NEAR(sol.at(t)[0], 0.1 * std::cos(w * t) + 0.2 * std::sin(w * t) / w, 1e-14);
}

TEST(ModalDynamics, TheRodSolutionStartsAtTheInitialStateAndMatchesVerletAsDtShrinks) {
  const RodScene rod = small_rod();
  const Body<1> body = rod.body();
  const ModalDynamics modes(linear_system(body));
  const Dofs u0 = rod.initial_displacement(), v0 = Dofs::Zero(body.dofs());
  const ModalSolution sol = modes.solution(u0, v0, all_dofs(body.dofs()));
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

TEST(ModalDynamics, HistoryByRotationsMatchesDirectEvaluation) {
  const RodScene rod = small_rod();
  const Body<1> body = rod.body();
  const ModalSolution sol = ModalDynamics(linear_system(body)).solution(rod.initial_displacement(),
                                                                         Dofs::Zero(body.dofs()), {10, 40, 62});
  const double dt = 1.95e-7;
  const Eigen::MatrixXd h = sol.history(dt, 3000);
  ASSERT_EQ(h.rows(), 3001);
  for (long k : {0L, 1L, 255L, 256L, 257L, 1999L, 3000L})
    EXPECT_LT((h.row(k).transpose() - sol.at(k * dt)).cwiseAbs().maxCoeff(), 1e-16) << "output " << k;
}

TEST(ModalDynamics, OmegaMaxIsVerletsExactStabilityLimit) {
  const RodScene rod = small_rod();
  const Body<1> body = rod.body();
  const double limit = 2.0 / ModalDynamics(linear_system(body), false).max_angular_frequency();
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

TEST(ModalDynamics, ConsistentMassFemMatchesVerletToo) {
  RodScene rod = small_rod();
  const FemBar bar(rod.fem_setup(FemMass::consistent));
  const ModalDynamics modes(bar.linear_system());
  const Dofs u0 = rod.fem_initial_displacement();
  const ModalSolution sol = modes.solution(u0, Dofs::Zero(bar.dofs()), all_dofs(bar.dofs()));
  EXPECT_LT((sol.at(0.0) - u0).cwiseAbs().maxCoeff(), 1e-15);
  // Irons' bound is below the exact limit 2 / omega_max.
  EXPECT_LE(bar.stable_time_step(), 2.0 / modes.max_angular_frequency() * (1.0 + 1e-12));
  Dofs u = u0, v = Dofs::Zero(bar.dofs());
  DynamicsOptions o;
  o.dt = 0.02 * bar.stable_time_step();
  o.steps = 5000;
  integrate(bar, u, v, o, [](long, double, const Dofs&, const Dofs&) {});
  EXPECT_LT((u - sol.at(o.dt * o.steps)).cwiseAbs().maxCoeff(), 1e-3 * rod.initial_strain * rod.length());
}

TEST(ModalDynamics, RefusesWhatItCannotDescribe) {
  Body<1> body = small_rod().body();
  EXPECT_THROW(ModalDynamics(linear_system(body), true, 10), Error);  // too many DOFs for the given limit
  const ModalDynamics no_vectors(linear_system(body), false);
  EXPECT_THROW((void)no_vectors.solution(Dofs::Zero(body.dofs()), Dofs::Zero(body.dofs()), {5}), Error);
  const ModalDynamics modes(linear_system(body));
  Dofs u0 = Dofs::Zero(body.dofs());
  u0[0] = 1e-3;  // a held point that does not start at 0
  EXPECT_THROW((void)modes.solution(u0, Dofs::Zero(body.dofs()), {5}), Error);
  body.set_body_force(5, Vec<1>(1.0));
  EXPECT_THROW((void)linear_system(body), Error);
}

}  // namespace
}  // namespace pdmls
