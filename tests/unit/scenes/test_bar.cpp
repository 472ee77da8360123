#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/material.hpp"
#include "pdmls/scenes/bar.hpp"

namespace pdmls {
namespace {

TEST(BarScene, IssueDefaultsLatticeAndIds) {
  const BarScene bar;
  EXPECT_EQ(bar.size(), 10000);
  const Points<3> x = bar.points();
  // Point index = LAMMPS id - 1 = i + nx (j + ny k); cell centres.
  EXPECT_EQ(x[bar.index(3, 2, 1)], Vec<3>(3.5e-3, 2.5e-3, 1.5e-3));
  EXPECT_DOUBLE_EQ(bar.length(), 0.1);
  EXPECT_DOUBLE_EQ(bar.micromodulus(), micromodulus<3>(200e9, 0.003015));
  const BodySetup<3> s = bar.setup();
  EXPECT_FALSE(s.surface_correction);
  EXPECT_FALSE(s.contact);
  EXPECT_DOUBLE_EQ(s.volumes[17], 1e-9);
}

TEST(BarScene, CentredStretchAndOrigin) {
  BarScene bar;
  bar.origin = {1.0, 0.0, 0.0};
  const Points<3> x = bar.points();
  EXPECT_DOUBLE_EQ(x[0][0], 1.0005);
  const Dofs u = bar.centred_stretch(x, 1e-3);
  EXPECT_NEAR(u[0], 1e-3 * (1.0005 - 1.05), 1e-18);
  EXPECT_NEAR(u[3 * bar.index(99, 0, 0)], -u[0], 1e-18);  // symmetric about the centre
  EXPECT_EQ(u[1], 0.0);
  bar.counts = {1, 10, 10};
  EXPECT_THROW(bar.validate(), Error);
  bar = BarScene{};
  bar.horizon = 0.5e-3;
  EXPECT_THROW(bar.validate(), Error);
}

}  // namespace
}  // namespace pdmls
