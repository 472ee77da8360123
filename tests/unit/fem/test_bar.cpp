#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/fem/bar.hpp"
#include "pdmls/scenes/rod.hpp"
#include "pdmls/time/explicit_dynamics.hpp"

namespace pdmls {
namespace {

// A uniform fixed-free bar of L = 1 m, E = 4 Pa, rho = 1 kg/m^3 (c = 2 m/s), A = 1 m^2.
FemBarSetup uniform_bar(int elements, FemMass mass) {
  FemBarSetup s;
  for (int i = 0; i <= elements; ++i) s.nodes.push_back(static_cast<double>(i) / elements);
  s.fixed.assign(s.nodes.size(), 0);
  s.fixed[0] = 1;
  s.youngs_modulus = 4.0;
  s.density = 1.0;  // c = 2 m/s
  s.mass = mass;
  return s;
}

TEST(FemBar, RigidTranslationHasNoForceAndLinearFieldsHaveNoInteriorForce) {
  for (FemMass m : {FemMass::lumped, FemMass::consistent}) {
    auto s = uniform_bar(10, m);
    s.fixed.clear();
    const FemBar bar(s);
    Dofs f;
    bar.forces(Dofs::Constant(11, 0.3), f);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-12);
    if (m == FemMass::lumped) {
      Dofs u(11);
      for (int i = 0; i <= 10; ++i) u[i] = 2.0 * s.nodes[i];
      bar.forces(u, f);
      for (int i = 1; i < 10; ++i) EXPECT_NEAR(f[i], 0.0, 1e-10) << i;
      EXPECT_LT(f[10], 0.0);  // the free end pulls back: the bar is stretched
    }
  }
}

TEST(FemBar, EnergyOfAUniformStrainAndMassAreExact) {
  for (FemMass m : {FemMass::lumped, FemMass::consistent}) {
    const FemBar bar(uniform_bar(7, m));
    Dofs u(8);
    for (int i = 0; i < 8; ++i) u[i] = 1e-3 * bar.nodes()[i];
    EXPECT_NEAR(bar.strain_energy(u), 0.5 * 4.0 * 1e-6 * 1.0, 1e-15);  // E eps^2 / 2 x volume
    EXPECT_NEAR(bar.kinetic_energy(Dofs::Constant(8, 2.0)), 0.5 * 1.0 * 4.0, 1e-13);  // rigid motion: 1/2 m v^2
  }
}

TEST(FemBar, LowestModeConvergesToTheContinuumAtSecondOrder) {
  // Released from the continuum's first mode u(x, 0) = sin(pi x / 2), the bar should pass through 0 at a
  // quarter period 4L / (4c); the FEM dispersion (phase error O(h^2)) leaves u(L) != 0 there. Verlet at
  // a tiny step adds nothing visible.
  auto period_error = [](int elements, FemMass m) {
    const FemBar bar(uniform_bar(elements, m));
    Dofs u(elements + 1), v = Dofs::Zero(elements + 1);
    for (int i = 0; i <= elements; ++i) u[i] = std::sin(M_PI * bar.nodes()[i] / 2.0);
    const double quarter = 1.0 / 2.0;  // L / c
    DynamicsOptions o;
    o.steps = 20000;
    o.dt = quarter / static_cast<double>(o.steps);
    integrate(bar, u, v, o, [](long, double, const Dofs&, const Dofs&) {});
    return std::abs(u[elements]);
  };
  for (FemMass m : {FemMass::lumped, FemMass::consistent}) {
    const double coarse = period_error(8, m), fine = period_error(16, m);
    EXPECT_GT(coarse / fine, 3.8) << to_string(m);
    EXPECT_LT(coarse / fine, 4.2) << to_string(m);
  }
}

TEST(FemBar, StableStepIsIronsElementBoundAndJacobianMatchesForces) {
  const FemBar lumped(uniform_bar(10, FemMass::lumped)), consistent(uniform_bar(10, FemMass::consistent));
  EXPECT_NEAR(lumped.stable_time_step(), 0.1 / 2.0, 1e-15);
  EXPECT_NEAR(consistent.stable_time_step(), 0.1 / (2.0 * std::sqrt(3.0)), 1e-15);
  Dofs u = Dofs::LinSpaced(11, 0.0, 1.0).array().square(), f;
  u[0] = 0.0;
  lumped.forces(u, f);
  EXPECT_LT((lumped.force_jacobian() * u - f).cwiseAbs().maxCoeff(), 1e-12 * f.cwiseAbs().maxCoeff());
  EXPECT_THROW((void)consistent.force_jacobian(), Error);
}

TEST(FemBar, TheRodSceneMeshHasHalfElementsAtBothEnds) {
  RodScene r;
  r.points = 20;
  const FemBarSetup s = r.fem_setup(FemMass::lumped);
  ASSERT_EQ(s.nodes.size(), 22u);
  EXPECT_EQ(s.nodes.front(), 0.0);
  EXPECT_NEAR(s.nodes[1], 0.5e-3, 1e-18);
  EXPECT_NEAR(s.nodes.back(), r.length(), 1e-15);
  EXPECT_EQ(s.fixed[0], 1);
  EXPECT_NEAR(r.fem_initial_displacement()[21], r.initial_strain * r.length(), 1e-18);
}

TEST(FemBar, RejectsBadSetups) {
  auto s = uniform_bar(4, FemMass::lumped);
  s.nodes[2] = s.nodes[1];
  EXPECT_THROW(FemBar{s}, Error);
  s = uniform_bar(4, FemMass::lumped);
  s.density = 0.0;
  EXPECT_THROW(FemBar{s}, Error);
  s = uniform_bar(4, FemMass::lumped);
  s.fixed.assign(5, 1);
  EXPECT_THROW(FemBar{s}, Error);
  EXPECT_THROW((void)parse_fem_mass("diagonal"), Error);
}

}  // namespace
}  // namespace pdmls
