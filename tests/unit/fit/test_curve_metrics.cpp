#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/curve_metrics.hpp"
#include "pdmls/fit/mls.hpp"

namespace pdmls {
namespace {

Eigen::VectorXd grid(double a, double b, int n) { return Eigen::VectorXd::LinSpaced(n, a, b); }

template <class F>
Eigen::VectorXd sample(const Eigen::VectorXd& x, F f) {
  return x.unaryExpr(f);
}

// MLS over `nodes` evaluated on `x` (every fit must be ok).
Eigen::VectorXd fit_on(const Mls<1>& mls, const Eigen::VectorXd& x, const Eigen::VectorXd& values) {
  Eigen::VectorXd out(x.size());
  ShapeFunctions<1> sf;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    mls.shape_functions(Vec<1>(x[k]), sf);
    EXPECT_EQ(sf.status, FitStatus::ok) << "x = " << x[k];
    out[k] = sf.value(values);
  }
  return out;
}

// The paper's Sec. 5 data: 41 nodes on [0, 2], delta = 3.015 dx.
Points<1> paper_nodes() {
  Points<1> p;
  for (int i = 0; i < 41; ++i) p.emplace_back(0.05 * i);
  return p;
}
constexpr double kDelta = 3.015 * 0.05;
double paper_curve(double x) { return (std::pow(x * x - 1.0, 3) + 0.5) * std::sin(2.0 * x); }

const Weight kWeights[] = {{WeightKind::exponential, 0.5},
                           {WeightKind::exponential_shifted, 0.5},
                           {WeightKind::cubic_spline},
                           {WeightKind::quartic_spline}};

TEST(LocalExtrema, CountsSlopeSignChanges) {
  // sin on [0, 6 pi]: maxima and minima at pi/2 + j pi, six of them; the ends do not count.
  EXPECT_EQ(local_extrema(sample(grid(0.0, 6.0 * std::numbers::pi, 601), [](double x) { return std::sin(x); })), 6);
  Eigen::VectorXd y(5);
  y << 0.0, 1.0, 1.0, 1.0, 0.0;  // a plateau between a rise and a fall is one maximum
  EXPECT_EQ(local_extrema(y), 1);
  y << 0.0, 1.0, 1.0, 1.0, 2.0;  // a plateau inside a rise is none
  EXPECT_EQ(local_extrema(y), 0);
  EXPECT_EQ(local_extrema(Eigen::VectorXd::Zero(1)), 0);
  EXPECT_EQ(local_extrema(Eigen::VectorXd()), 0);
}

TEST(LocalExtrema, FlatToleranceIgnoresRoundingNoise) {
  Eigen::VectorXd y = Eigen::VectorXd::Constant(100, 3.0);
  for (Eigen::Index k = 0; k < y.size(); k += 2) y[k] += 4e-16;
  EXPECT_EQ(local_extrema(y, 0.0), 98);
  EXPECT_EQ(local_extrema(y, 1e-12), 0);
  EXPECT_THROW((void)local_extrema(y, -1.0), Error);
  EXPECT_THROW((void)local_extrema(y, std::nan("")), Error);
}

TEST(SpuriousExtrema, CountsWhatTheFitAddsOrRemoves) {
  const Eigen::VectorXd x = grid(0.0, 1.0, 4001);
  const Eigen::VectorXd truth = sample(x, [](double s) { return std::sin(6.0 * std::numbers::pi * s); });  // 6 extrema
  EXPECT_EQ(spurious_extrema(truth, truth), 0);
  // A wiggle 0.1 sin(40 pi x) on a line: slope 1 + 4 pi cos(40 pi x) changes sign twice per period, 20 periods.
  const Eigen::VectorXd line = x;
  const Eigen::VectorXd wiggly = sample(x, [](double s) { return s + 0.1 * std::sin(40.0 * std::numbers::pi * s); });
  EXPECT_EQ(spurious_extrema(wiggly, line), 40);
  EXPECT_EQ(spurious_extrema(Eigen::VectorXd::Zero(x.size()), truth), -6);  // smoothed away
  EXPECT_THROW((void)spurious_extrema(truth, line.head(10)), Error);
}

TEST(MaxJump, MeasuresAStepAndIgnoresSmoothErrors) {
  const Eigen::VectorXd x = grid(0.0, 1.0, 1001);  // x0 = 0.3005 lies between samples 300 and 301
  const Eigen::VectorXd truth = sample(x, [](double s) { return std::sin(3.0 * s); });
  const Eigen::VectorXd smooth = truth + sample(x, [](double s) { return 0.1 * (s - 0.3) * (s - 0.3); });
  EXPECT_LT(max_jump(smooth, truth), 1e-12);  // a quadratic error has constant second differences
  const Eigen::VectorXd stepped = smooth + sample(x, [](double s) { return s > 0.3005 ? 0.02 : 0.0; });
  EXPECT_NEAR(max_jump(stepped, truth), 0.02, 1e-12);
  // A kink (slope jump 2 at the sample 0.5) is O(h): D = -h then +h, so h |s| / 2 = 1e-3.
  const Eigen::VectorXd kinked = truth + sample(x, [](double s) { return std::abs(s - 0.5); });
  EXPECT_NEAR(max_jump(kinked, truth), 1e-3, 1e-12);
  // Steep data do not count: the plain max |D_k| would be 3e-3 here, this one is O(h^3).
  EXPECT_LT(max_jump(truth + 3.0 * x, truth), 1e-12);
  EXPECT_EQ(max_jump(truth.head(3), truth.head(3)), 0.0);
  EXPECT_THROW((void)max_jump(truth, truth.head(10)), Error);
}

TEST(CurveMetrics, AReproducedPolynomialHasNoErrorNoSpuriousExtremaNoJump) {
  // Every weight, the truncated exponential included: reproduction does not care whether w is continuous.
  const Points<1> nodes = paper_nodes();
  const Eigen::VectorXd x = grid(0.0, 2.0, 2001);
  for (const int degree : {1, 2, 3}) {
    // A degree-k polynomial with k - 1 interior extrema on [0, 2] (roots of its derivative at 0.5, 1.5).
    auto p = [degree](double s) {
      if (degree == 1) return 2.0 * s - 1.0;
      if (degree == 2) return (s - 0.5) * (s - 0.5);
      return s * s * s / 3.0 - s * s + 0.75 * s;
    };
    Eigen::VectorXd values(41);
    for (int i = 0; i < 41; ++i) values[i] = p(nodes[static_cast<std::size_t>(i)][0]);
    const Eigen::VectorXd truth = sample(x, p);
    for (const Weight& w : kWeights) {
      MlsOptions o;
      o.degree = degree;
      o.weight = w;
      o.radius = 1.5 * kDelta;
      const Eigen::VectorXd fit = fit_on(Mls<1>(nodes, o), x, values);
      EXPECT_LT((fit - truth).cwiseAbs().maxCoeff(), 1e-12) << w.name() << " degree " << degree;
      EXPECT_EQ(spurious_extrema(fit, truth), 0) << w.name() << " degree " << degree;
      EXPECT_EQ(local_extrema(truth), degree - 1);
      EXPECT_LT(max_jump(fit, truth), 1e-12) << w.name() << " degree " << degree;
    }
  }
}

TEST(CurveMetrics, TheTruncatedExponentialJumpsByTheKnownAmountAndTheSplinesDoNot) {
  // Degree 0 (Shepard) on nodes 0, 1, 2 with values 0, 0, 1 and R = 1.5: for x just below 0.5 only
  // nodes 0 and 1 are in the support and u = 0; just above, node 2 enters at d = 1 with weight
  // e1 = exp(-1/alpha^2), so u jumps by e1 / (w(0.5/1.5) + w(0.5/1.5) + e1) (both at d = 1/3).
  const Points<1> nodes{Vec<1>(0.0), Vec<1>(1.0), Vec<1>(2.0)};
  const Eigen::Vector3d values(0.0, 0.0, 1.0);
  const Eigen::VectorXd x = grid(0.2, 0.8, 6001);  // 0.5 lies between samples (h = 1e-4, offset 0.5e-4)
  const Eigen::VectorXd shifted = (x.array() + 0.5e-4).matrix();
  for (const double alpha : {0.5, 0.4}) {
    MlsOptions o;
    o.degree = 0;
    o.radius = 1.5;
    o.weight = {WeightKind::exponential, alpha};
    const double e1 = std::exp(-1.0 / (alpha * alpha)), w3 = std::exp(-1.0 / (9.0 * alpha * alpha));
    const double jump = e1 / (2.0 * w3 + e1);
    const Eigen::VectorXd fit = fit_on(Mls<1>(nodes, o), shifted, values);
    EXPECT_NEAR(max_jump(fit, Eigen::VectorXd::Zero(fit.size())), jump, 2e-3 * jump) << "alpha " << alpha;
  }
  for (const Weight& w : {kWeights[2], kWeights[3]}) {
    MlsOptions o;
    o.degree = 0;
    o.radius = 1.5;
    o.weight = w;
    const Eigen::VectorXd fit = fit_on(Mls<1>(nodes, o), shifted, values);
    EXPECT_LT(max_jump(fit, Eigen::VectorXd::Zero(fit.size())), 1e-9) << w.name();  // C2 weights: O(h^3)
  }
}

TEST(CurveMetrics, OnThePaperDataOnlyTheTruncatedExponentialKeepsAJumpAsTheGridIsRefined) {
  const Points<1> nodes = paper_nodes();
  Eigen::VectorXd values(41);
  for (int i = 0; i < 41; ++i) values[i] = paper_curve(nodes[static_cast<std::size_t>(i)][0]);
  auto jump = [&](const Weight& w, int points) {
    MlsOptions o;
    o.degree = 2;
    o.weight = w;
    o.radius = kDelta;
    const Eigen::VectorXd x = grid(0.0, 2.0, points);
    return max_jump(fit_on(Mls<1>(nodes, o), x, values), sample(x, paper_curve));
  };
  const double coarse = jump(kWeights[0], 2001), fine = jump(kWeights[0], 20001);
  EXPECT_GT(coarse, 1e-3);
  EXPECT_NEAR(fine / coarse, 1.0, 0.5);  // a discontinuity does not shrink with h
  for (const Weight& w : {kWeights[1], kWeights[2], kWeights[3]}) {
    // The shifted exponential is only C0 at d = 1 (kinks: O(h)), the splines C2 (O(h^3)).
    EXPECT_LT(jump(w, 20001), 1e-2 * fine) << w.name();
    EXPECT_LT(jump(w, 20001), 0.2 * jump(w, 2001)) << w.name();
  }
}

}  // namespace
}  // namespace pdmls
