#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/static_solution.hpp"
#include "pdmls/scenes/plate.hpp"
#include "pdmls/time/adaptive_dynamic_relaxation.hpp"

namespace pdmls {
namespace {

TEST(PlateScene, MatchesTheBookSetUp) {
  const PlateScene plate;
  const Body<2> body = plate.body();
  ASSERT_EQ(body.size(), 5000);
  EXPECT_NEAR(body.points()[0][0], -0.495, 1e-15);
  EXPECT_NEAR(body.points()[4999][1], 0.245, 1e-15);
  EXPECT_DOUBLE_EQ(body.volumes()[17], 1e-6);
  const double delta = 3.015e-2, c = 9.0 * 200e9 / (std::numbers::pi * 0.01 * delta * delta * delta);
  EXPECT_NEAR(plate.micromodulus() / c, 1.0, 1e-15);
  EXPECT_NEAR(plate.adr_mass() / (0.25 * std::numbers::pi * delta * delta * 0.01 * c / 0.01 * 5.0), 1.0, 1e-15);
  // Body force +-p/dx on the end columns only; it adds up to p times the end area, and balances.
  Vec<2> total = Vec<2>::Zero();
  double right = 0.0;
  for (int i = 0; i < body.size(); ++i) {
    const Vec<2> b = body.body_force().segment<2>(2 * i);
    const double x = body.points()[i][0];
    if (std::abs(x) < 0.49) EXPECT_EQ(b.norm(), 0.0) << "point " << i;
    else EXPECT_DOUBLE_EQ(b[0], std::copysign(2e10, x));
    EXPECT_EQ(b[1], 0.0);
    total += b * body.volumes()[i];
    if (x > 0.0) right += b[0] * body.volumes()[i];
  }
  EXPECT_LT(total.norm(), 1e-6);
  EXPECT_NEAR(right, 200e6 * 0.5 * 0.01, 1e-3);  // p W h [N]
  EXPECT_TRUE(plate.contains(Vec<2>(0.5, -0.25)));
  EXPECT_FALSE(plate.contains(Vec<2>(0.5001, 0.0)));
}

TEST(PlateScene, RejectsBadFields) {
  PlateScene plate;
  plate.dx = -1.0;
  EXPECT_THROW((void)plate.body(), Error);
  plate = PlateScene{};
  plate.points_y = 2;
  EXPECT_THROW((void)plate.body(), Error);
  plate = PlateScene{};
  plate.stress = 0.0;
  EXPECT_THROW((void)plate.body(), Error);
}

// ADR (the book's scheme with the book's mass) converges to the solution of the same discrete
// equations that Newton + sparse Cholesky finds directly.
TEST(PlateScene, AdrOnASmallPlateAgreesWithTheDirectSolve) {
  for (const bool correction : {true, false}) {
    PlateScene plate;
    plate.points_x = 20;
    plate.points_y = 10;
    plate.surface_correction = correction;
    const Body<2> body = plate.body();
    const StaticSolution direct = solve_static(body);
    ASSERT_TRUE(direct.converged);
    Dofs u = Dofs::Zero(body.dofs());
    AdrOptions opt;
    opt.mass = plate.adr_mass();
    opt.max_steps = 20000;
    opt.tol = 1e-12;
    const AdrResult r = relax(body, u, opt, [](long, const Dofs&, double) {});
    EXPECT_TRUE(r.converged) << "residual " << r.residual;
    EXPECT_LT((u - direct.u).cwiseAbs().maxCoeff(), 1e-10 * direct.u.cwiseAbs().maxCoeff())
        << "surface correction " << correction << " after " << r.steps << " steps";
  }
}

}  // namespace
}  // namespace pdmls
