#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/analytic/rod.hpp"
#include "pdmls/core/error.hpp"

namespace pdmls {
namespace {

RodVibration paper_rod() { return {1.0, 1e-3, std::sqrt(200e9 / 7850.0)}; }

TEST(RodVibration, ClosedFormIsTheInitialShapeAtRestAndInvertedAtHalfPeriod) {
  const auto rod = paper_rod();
  const double half_period = 2.0 * rod.length / rod.wave_speed;  // period 4L/c
  for (double x : {0.0, 0.1, 0.4995, 0.9, 1.0}) {
    EXPECT_NEAR(rod.displacement(x, 0.0), 1e-3 * x, 1e-18);
    EXPECT_NEAR(rod.displacement(x, half_period), -1e-3 * x, 1e-15);
    EXPECT_NEAR(rod.displacement(x, 2.0 * half_period), 1e-3 * x, 1e-15);
    EXPECT_EQ(rod.velocity(x, 0.0), 0.0) << x;
  }
  EXPECT_NEAR(rod.displacement(0.0, 1.234e-4), 0.0, 1e-18);  // the fixed end never moves
}

TEST(RodVibration, SeriesConvergesToTheClosedForm) {
  const auto rod = paper_rod();
  // The tail of Eq. 30 after N terms is bounded by 8 eps0 L / pi^2 * sum_{n>=N} 1/(2n+1)^2
  // < 8 eps0 L / pi^2 / (4N - 2).
  for (int terms : {10, 100, 10000}) {
    const double bound = 8e-3 / (M_PI * M_PI) / (4.0 * terms - 2.0);
    double worst = 0.0;
    for (double x : {0.05, 0.4991, 0.4995, 0.4997, 0.77, 1.0})
      for (double t : {0.0, 1e-5, 1.95e-7 * 12345, 2.5e-3, 4.87e-3}) {
        worst = std::max(worst, std::abs(rod.series(x, t, terms) - rod.displacement(x, t)));
      }
    EXPECT_LT(worst, bound) << terms << " terms";
    EXPECT_GT(worst, 0.0);
  }
}

TEST(RodVibration, VelocityIsTheTimeDerivative) {
  const auto rod = paper_rod();
  const double h = 1e-9;
  for (double x : {0.2, 0.4995, 0.8})
    for (double t : {1e-5, 3.3e-4, 1.1e-3}) {
      const double fd = (rod.displacement(x, t + h) - rod.displacement(x, t - h)) / (2.0 * h);
      EXPECT_NEAR(rod.velocity(x, t), fd, 1e-6 * rod.wave_speed * 1e-3) << x << " " << t;
    }
}

TEST(RodVibration, HistoryIsTheDisplacementAtEachOutput) {
  const auto rod = paper_rod();
  const Eigen::MatrixXd h = rod.history({0.25, 0.4995}, 1.95e-7, 300);
  ASSERT_EQ(h.rows(), 301);
  ASSERT_EQ(h.cols(), 2);
  EXPECT_EQ(h(0, 1), rod.displacement(0.4995, 0.0));
  EXPECT_EQ(h(300, 0), rod.displacement(0.25, 300 * 1.95e-7));
  EXPECT_THROW((void)rod.history({0.5}, 0.0, 10), Error);
}

TEST(RodVibration, RejectsBadArguments) {
  auto rod = paper_rod();
  EXPECT_THROW((void)rod.series(0.5, 0.0, 0), Error);
  rod.wave_speed = 0.0;
  EXPECT_THROW((void)rod.displacement(0.5, 0.0), Error);
}

}  // namespace
}  // namespace pdmls
