#include <random>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/geometry/kd_tree.hpp"
#include "pdmls/geometry/lattice.hpp"

namespace pdmls {
namespace {

TEST(Lattice, CentredPlateMatchesTheBookCoordinates) {
  const auto p = centred_lattice_points<2>(0.01, {100, 50});
  ASSERT_EQ(p.size(), 5000U);
  EXPECT_NEAR(p[0][0], -0.495, 1e-15);
  EXPECT_NEAR(p[0][1], -0.245, 1e-15);
  EXPECT_NEAR(p[99][0], 0.495, 1e-14);  // axis 0 varies fastest
  EXPECT_NEAR(p[100][1], -0.235, 1e-15);
}

TEST(Lattice, GridPointsSpanBothEndsWithAxis0Fastest) {
  const auto g = grid_points<2>(Vec<2>(0.0, 1.0), Vec<2>(1.0, 0.5), {5, 3});
  ASSERT_EQ(g.size(), 15U);
  EXPECT_EQ(g[0], Vec<2>(0.0, 1.0));
  EXPECT_EQ(g[1], Vec<2>(0.25, 1.0));
  EXPECT_EQ(g[4], Vec<2>(1.0, 1.0));  // the last point is `last` exactly
  EXPECT_EQ(g[5], Vec<2>(0.0, 0.75));
  EXPECT_EQ(g[14], Vec<2>(1.0, 0.5));
  const auto single = grid_points<3>(Vec<3>(0.1, 0.2, 0.3), Vec<3>(0.1, 9.0, 0.3), {1, 2, 1});
  ASSERT_EQ(single.size(), 2U);
  EXPECT_EQ(single[1], Vec<3>(0.1, 9.0, 0.3));
  EXPECT_THROW((grid_points<1>(Vec<1>(0.0), Vec<1>(1.0), {0})), Error);
}

TEST(Lattice, RejectsNonPositiveSpacingAndCounts) {
  EXPECT_THROW((lattice_points<1>(Vec<1>(0.0), -1.0, {3})), Error);
  EXPECT_THROW((lattice_points<2>(Vec<2>(0.0, 0.0), 1.0, {3, 0})), Error);
}

template <int Dim>
void expect_same_as_brute_force(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Points<Dim> points(800);
  for (auto& p : points)
    for (int d = 0; d < Dim; ++d) p[d] = unit(rng);
  const KdTree<Dim> tree(points);
  std::vector<int> found;
  for (int q = 0; q < 50; ++q) {
    const Vec<Dim> x = points[q * 7];  // queries on nodes exercise the inclusive boundary
    const double r = 0.05 + 0.2 * unit(rng);
    tree.within(x, r, found);
    std::vector<int> brute;
    for (int j = 0; j < static_cast<int>(points.size()); ++j)
      if ((points[j] - x).squaredNorm() <= r * r) brute.push_back(j);
    ASSERT_EQ(found, brute) << "seed " << seed << " query " << q;
  }
}

TEST(KdTree, RadiusSearchEqualsBruteForceIn1D2D3D) {
  expect_same_as_brute_force<1>(11U);
  expect_same_as_brute_force<2>(12U);
  expect_same_as_brute_force<3>(13U);
}

TEST(KdTree, RadiusIsInclusiveOnALattice) {
  // Lattice distances hit the radius exactly: 2 dx must be found at r = 2 dx.
  const auto points = lattice_points<1>(Vec<1>(0.0), 0.25, {9});
  const KdTree<1> tree(points);
  std::vector<int> found;
  tree.within(points[4], 0.5, found);
  EXPECT_EQ(found, (std::vector<int>{2, 3, 4, 5, 6}));
}

}  // namespace
}  // namespace pdmls
