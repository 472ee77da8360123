#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/nodal_weights.hpp"
#include "pdmls/geometry/lattice.hpp"

namespace pdmls {
namespace {

Points<1> rod_nodes() { return lattice_points<1>(Vec<1>(0.0005), 1e-3, {200}); }

double apply(const NodalWeights& w, const Eigen::VectorXd& values) {
  double s = 0.0;
  for (std::size_t k = 0; k < w.node.size(); ++k) s += w.weight[static_cast<Eigen::Index>(k)] * values[w.node[k]];
  return s;
}

Eigen::VectorXd quadratic(const Points<1>& x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) v[static_cast<Eigen::Index>(i)] = 1.0 + 3.0 * x[i][0] - 7.0 * x[i][0] * x[i][0];
  return v;
}

TEST(NodalWeights, NearestNodeAndWindows) {
  const Points<1> x = rod_nodes();
  const NodalWeights w = nearest_node_weights(x, Vec<1>(0.0991));
  ASSERT_EQ(w.node.size(), 1u);
  EXPECT_EQ(w.node[0], 99);  // x = 0.0995
  EXPECT_EQ(window_nodes(x, Vec<1>(0.1), 1.6e-3), (std::vector<int>{98, 99, 100, 101}));
  EXPECT_EQ(window_nodes(x, Vec<1>(0.1), std::numeric_limits<double>::infinity()).size(), 200u);
  EXPECT_THROW((void)nearest_node_weights(Points<1>{}, Vec<1>(0.0)), Error);
}

TEST(NodalWeights, LeastSquaresAndMlsReproduceAQuadratic) {
  const Points<1> x = rod_nodes();
  const Eigen::VectorXd v = quadratic(x);
  const double p = 0.09937, exact = 1.0 + 3.0 * p - 7.0 * p * p;
  for (LsSolver solver : {LsSolver::normal_equations, LsSolver::mapped_qr}) {
    const NodalWeights ls = least_squares_weights(x, window_nodes(x, Vec<1>(p), 3.015e-3), Vec<1>(p), 2, solver);
    ASSERT_EQ(ls.status, FitStatus::ok);
    EXPECT_NEAR(apply(ls, v), exact, 1e-9) << to_string(solver);
  }
  MlsOptions o;
  o.degree = 2;
  o.radius = 3.015e-3;
  const NodalWeights mls = mls_weights(Mls<1>(x, o), Vec<1>(p));
  ASSERT_EQ(mls.status, FitStatus::ok);
  EXPECT_NEAR(apply(mls, v), exact, 1e-12);
  EXPECT_NEAR(mls.weight.sum(), 1.0, 1e-13);
}

TEST(NodalWeights, TroubleIsAStatusNotNaN) {
  const Points<1> x = rod_nodes();
  MlsOptions o;
  o.degree = 3;
  o.radius = 1.2e-3;  // 2-3 nodes with weight for 4 basis terms
  const NodalWeights mls = mls_weights(Mls<1>(x, o), Vec<1>(0.1));
  EXPECT_EQ(mls.status, FitStatus::too_few_neighbours);
  EXPECT_EQ(mls.weight.size(), 0);
  EXPECT_THROW((void)least_squares_weights(x, {3, 4}, Vec<1>(0.004), 2, LsSolver::mapped_qr), Error);
}

}  // namespace
}  // namespace pdmls
