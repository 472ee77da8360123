#include <gtest/gtest.h>

#include "pdmls/scenes/rod.hpp"
#include "pdmls/time/timed_model.hpp"

namespace pdmls {
namespace {

TEST(TimedModel, CountsForceEvaluationsAndChangesNothing) {
  RodScene scene;
  scene.points = 50;
  const Body<1> body = scene.body();
  DynamicsOptions opt;
  opt.dt = 1e-7;
  opt.steps = 20;
  Dofs u = scene.initial_displacement(), v = Dofs::Zero(body.dofs());
  Dofs ut = u, vt = v;
  (void)integrate(body, u, v, opt, [](long, double, const Dofs&, const Dofs&) {});
  const TimedModel<Body<1>> timed{body};
  (void)integrate(timed, ut, vt, opt, [](long, double, const Dofs&, const Dofs&) {});
  EXPECT_EQ(timed.calls, opt.steps + 1);  // the initial evaluation and one per step
  EXPECT_GT(timed.wall, 0.0);
  EXPECT_GE(timed.cpu, 0.0);
  EXPECT_EQ(ut, u);
  EXPECT_EQ(vt, v);
}

}  // namespace
}  // namespace pdmls
