#include <cmath>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/time/cvode.hpp"

namespace pdmls {
namespace {

// A chain of unit masses (rho = 1) joined by springs, fixed at both ends: rho u'' = K u with K
// tridiagonal (bandwidth 1). Modes: u_k = sin(k pi j / (n + 1)), omega_k = 2 sqrt(s) sin(k pi / (2 (n + 1))).
struct Chain {
  int n = 8;
  double spring = 4.0;
  [[nodiscard]] Eigen::Index dofs() const { return n; }
  [[nodiscard]] double density() const { return 1.0; }
  void forces(const Dofs& u, Dofs& f) const { f = stiffness() * u; }
  [[nodiscard]] Eigen::SparseMatrix<double> stiffness() const {
    Eigen::SparseMatrix<double> K(n, n);
    for (int i = 0; i < n; ++i) {
      K.insert(i, i) = -2.0 * spring;
      if (i > 0) K.insert(i, i - 1) = spring;
      if (i + 1 < n) K.insert(i, i + 1) = spring;
    }
    return K;
  }
  [[nodiscard]] Dofs mode(int k) const {
    Dofs u(n);
    for (int j = 0; j < n; ++j) u[j] = std::sin(k * M_PI * (j + 1) / (n + 1));
    return u;
  }
  [[nodiscard]] double omega(int k) const { return 2.0 * std::sqrt(spring) * std::sin(k * M_PI / (2.0 * (n + 1))); }
};

double mode_error(CvodeMethod method, double rtol, CvodeStats* stats = nullptr) {
  const Chain chain;
  CvodeOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol_displacement = o.atol_velocity = 1e-14;
  CvodeDynamics cv(chain, o, [&](const Dofs&) { return chain.stiffness(); });
  const Dofs u0 = chain.mode(1) + 0.5 * chain.mode(3);
  cv.init(u0, Dofs::Zero(chain.n));
  Dofs u, v;
  double err = 0.0;
  for (int s = 1; s <= 20; ++s) {
    const double t = 0.5 * s;
    cv.advance(t, u, v);
    const Dofs exact = chain.mode(1) * std::cos(chain.omega(1) * t) + 0.5 * chain.mode(3) * std::cos(chain.omega(3) * t);
    err = std::max(err, (u - exact).cwiseAbs().maxCoeff());
  }
  if (stats) *stats = cv.stats();
  return err;
}

TEST(Cvode, AdamsAtTightToleranceFollowsTheExactModes) {
  CvodeStats s;
  EXPECT_LT(mode_error(CvodeMethod::adams, 1e-11, &s), 1e-8);
  EXPECT_GT(s.steps, 0);
  EXPECT_EQ(s.jac_evals, 0);
}

TEST(Cvode, BdfWithTheBandedJacobianConvergesWithTheTolerance) {
  CvodeStats s;
  const double loose = mode_error(CvodeMethod::bdf, 1e-5), tight = mode_error(CvodeMethod::bdf, 1e-9, &s);
  EXPECT_LT(tight, 1e-6);
  EXPECT_LT(tight, 1e-2 * loose);
  EXPECT_GT(s.jac_evals, 0);
  const Chain chain;
  CvodeOptions o;
  o.method = CvodeMethod::bdf;
  CvodeDynamics cv(chain, o, [&](const Dofs&) { return chain.stiffness(); });
  EXPECT_EQ(cv.stiffness_bandwidth(), 1);
}

TEST(Cvode, BdfOnAStiffSystemTakesStepsSetByTheSlowMode) {
  // Two uncoupled oscillators, omega = 1 and 1e4, only the slow one excited: BDF's step count is set
  // by the slow mode, not by the fast one's stability limit (which would need > 1e4 steps to t = 10).
  struct Stiff {
    [[nodiscard]] Eigen::Index dofs() const { return 2; }
    [[nodiscard]] double density() const { return 1.0; }
    void forces(const Dofs& u, Dofs& f) const {
      f.resize(2);
      f << -u[0], -1e8 * u[1];
    }
  } model;
  Eigen::SparseMatrix<double> K(2, 2);
  K.insert(0, 0) = -1.0;
  K.insert(1, 1) = -1e8;
  CvodeOptions o;
  o.method = CvodeMethod::bdf;
  o.rtol = 1e-8;
  o.atol_displacement = o.atol_velocity = 1e-12;
  CvodeDynamics cv(model, o, [&](const Dofs&) { return K; });
  cv.init(Eigen::Vector2d(1.0, 0.0), Dofs::Zero(2));
  Dofs u, v;
  cv.advance(10.0, u, v);
  EXPECT_NEAR(u[0], std::cos(10.0), 1e-5);
  EXPECT_LT(std::abs(u[1]), 1e-8);
  EXPECT_LT(cv.stats().steps, 5000);
}

TEST(Cvode, PrintsAllStatistics) {
  const Chain chain;
  CvodeDynamics cv(chain, CvodeOptions{});
  cv.init(chain.mode(1), Dofs::Zero(chain.n));
  Dofs u, v;
  cv.advance(1.0, u, v);
  const std::string table = cv.all_stats(false), csv = cv.all_stats(true);
  EXPECT_NE(table.find("Steps"), std::string::npos) << table;
  EXPECT_NE(csv.find("Steps"), std::string::npos) << csv;
}

TEST(Cvode, RefusesBadOptionsNamingThem) {
  const Chain chain;
  CvodeOptions o;
  o.rtol = -1.0;
  EXPECT_THROW(CvodeDynamics(chain, o), Error);
  o = CvodeOptions{};
  o.method = CvodeMethod::bdf;
  try {
    CvodeDynamics cv(chain, o);
    FAIL() << "BDF without a stiffness was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_NE(std::string(e.what()).find("BDF needs a stiffness"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_cvode_method("rk4"), Error);
}

TEST(Cvode, TooMuchWorkNamesTheFunctionAndTheFlag) {
  const Chain chain;
  CvodeOptions o;
  o.max_steps = 5;
  CvodeDynamics cv(chain, o);
  cv.init(chain.mode(1), Dofs::Zero(chain.n));
  Dofs u, v;
  try {
    cv.advance(100.0, u, v);
    FAIL() << "no error after 5 steps";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::numerics);
    EXPECT_NE(what.find("CVode failed with CV_TOO_MUCH_WORK (-1)"), std::string::npos) << what;
  }
}

TEST(Cvode, AThrowingOrNonFiniteForceBecomesANamedError) {
  struct Bad {
    bool nan = false;
    [[nodiscard]] Eigen::Index dofs() const { return 1; }
    [[nodiscard]] double density() const { return 1.0; }
    void forces(const Dofs& u, Dofs& f) const {
      if (!nan) fail_input("the force function refuses");
      f = Dofs::Constant(1, std::nan("")) + u;
    }
  };
  for (bool nan : {false, true}) {
    Bad model{nan};
    CvodeDynamics cv(model, CvodeOptions{});
    Dofs u, v;
    try {
      cv.init(Dofs::Ones(1), Dofs::Zero(1));
      cv.advance(1.0, u, v);
      FAIL() << "no error";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("CVode failed with CV_"), std::string::npos) << what;
      EXPECT_NE(what.find(nan ? "non-finite force" : "the force function refuses"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace pdmls
