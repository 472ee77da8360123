// Body::forces runs on OpenMP threads and promises the same bits for any thread count
// (each point sums its own bonds in one fixed order). Checked on the rod and the plate scenes,
// large enough for the threaded path, at a deformed state with every point moving.

#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "pdmls/scenes/plate.hpp"
#include "pdmls/scenes/rod.hpp"

namespace pdmls {
namespace {

template <int Dim>
void expect_bitwise_equal_for_1_and_2_threads(const Body<Dim>& body, double amplitude) {
  ASSERT_GT(body.bond_count(), 20000) << "too small for the threaded force loop";
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Dofs u(body.dofs());
  for (Eigen::Index k = 0; k < u.size(); ++k) u[k] = amplitude * unit(rng);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Dofs one;
  body.forces(u, one);
  omp_set_num_threads(2);
  Dofs two;
  body.forces(u, two);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  for (Eigen::Index k = 0; k < one.size(); ++k) ASSERT_EQ(one[k], two[k]) << "dof " << k;
  EXPECT_GT(one.cwiseAbs().maxCoeff(), 0.0);
}

TEST(BodyThreads, RodForcesAreBitwiseTheSameOn1And2Threads) {
  RodScene rod;
  rod.points = 8000;
  rod.dx = 1.0 / rod.points;
  expect_bitwise_equal_for_1_and_2_threads<1>(rod.body(), 1e-2 * rod.dx);
}

TEST(BodyThreads, PlateForcesAreBitwiseTheSameOn1And2Threads) {
  const PlateScene plate;  // 100 x 50 points, 134636 bonds, with the boundary-layer body force
  expect_bitwise_equal_for_1_and_2_threads<2>(plate.body(), 1e-2 * plate.dx);
}

}  // namespace
}  // namespace pdmls
