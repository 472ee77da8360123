#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/geometry/lattice.hpp"
#include "pdmls/pd/static_solution.hpp"
#include "pdmls/pd/stiffness.hpp"
#include "pdmls/scenes/plate.hpp"

namespace pdmls {
namespace {

// The paper's plate (h = dx = 0.01 m, delta = 3.015 dx, p = 200 MPa on the end columns), smaller.
PlateScene small_plate(int nx, int ny) {
  PlateScene plate;
  plate.points_x = nx;
  plate.points_y = ny;
  return plate;
}

TEST(RigidBodyModes, AreOrthonormalAndInTheNullSpaceOfTheStiffness) {
  const Body<2> body = small_plate(9, 6).body();
  const Eigen::MatrixXd R = rigid_body_modes(body.points());
  ASSERT_EQ(R.cols(), 3);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  const Eigen::SparseMatrix<double> K = linear_stiffness(body);
  EXPECT_LT((K * R).norm(), 1e-9 * Eigen::MatrixXd(K).norm());
  EXPECT_EQ(rigid_body_modes(lattice_points<1>(Vec<1>(0.0), 1.0, {5})).cols(), 1);
  EXPECT_EQ(rigid_body_modes(lattice_points<3>(Vec<3>::Zero(), 1.0, {3, 3, 3})).cols(), 6);
}

TEST(SolveStatic, NewtonReachesEquilibriumOfTheNonlinearForcesWithoutRigidMotion) {
  const Body<2> body = small_plate(14, 8).body();
  const StaticSolution s = solve_static(body);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.residual, 1e-11);
  EXPECT_LE(s.iterations, 4);  // quadratic convergence from the linear solution
  EXPECT_EQ(s.rigid_modes, 3);
  EXPECT_LT(s.load_imbalance, 1e-15);
  EXPECT_LT(s.constraint_force, 1e-12);  // the constraint only removes rigid motion
  EXPECT_LT(s.rigid_content, 1e-12);     // symmetric problem: R^T u = 0 as well
  Dofs f;
  body.forces(s.u, f);
  EXPECT_LT(f.norm(), 1e-11 * body.body_force().norm());
  // The nonlinear answer differs from the linear one (the first Newton step) by O(strain).
  EXPECT_GT(s.residual_history.at(1), 1e-6);
  // Mirror symmetry of the load: u_x odd in x, u_y odd in y.
  const int n = body.size();
  for (int i = 0; i < n; ++i) EXPECT_NEAR(s.u[2 * i], -s.u[2 * (n - 1 - i)], 1e-15) << "point " << i;
}

TEST(SolveStatic, FixedPointsHoldTheBodyWithoutAConstraint) {
  BodySetup<2> setup = small_plate(12, 6).setup();
  setup.fixed.assign(setup.points.size(), 0);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 3; ++i) setup.fixed[j * 12 + i] = 1;  // a clamped left end, three columns deep
  Body<2> body(setup);
  for (int j = 0; j < 6; ++j) body.set_body_force(j * 12 + 11, Vec<2>(1e10, 0.0));  // not equilibrated: fine
  const StaticSolution s = solve_static(body);
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.rigid_modes, 0);
  for (int i = 0; i < body.size(); ++i) {
    if (body.is_fixed(i)) {
      EXPECT_EQ(s.u.segment<2>(2 * i).norm(), 0.0);
    }
  }
  EXPECT_GT(s.u[2 * 11], 0.0);
}

TEST(SolveStatic, RejectsALoadThatIsNotSelfEquilibratedOnAFreeBody) {
  Body<2> body = small_plate(8, 5).body();
  body.set_body_force(7, Vec<2>(1e9, 0.0));
  EXPECT_THROW((void)solve_static(body), Error);
  const Body<2> unloaded(small_plate(8, 5).setup());
  EXPECT_THROW((void)solve_static(unloaded), Error);
  const Body<2> ok = small_plate(8, 5).body();
  EXPECT_THROW((void)solve_static(ok, {0, 1e-11}), Error);
  EXPECT_THROW((void)solve_static(ok, {5, 0.0}), Error);
}

}  // namespace
}  // namespace pdmls
