// GCC 12 + AVX-512: -Wmaybe-uninitialized false positives inside Eigen's packet code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/least_squares.hpp"
#include "pdmls/geometry/lattice.hpp"

namespace pdmls {
namespace {

Points<1> line(int count, double low, double high) {
  Points<1> points;
  for (int i = 0; i < count; ++i) points.emplace_back(low + (high - low) * i / (count - 1));
  return points;
}

// A polynomial of total degree `degree` in x with seeded coefficients (all terms present).
template <int Dim>
double poly(const Vec<Dim>& x, int degree, unsigned seed) {
  const PolynomialBasis<Dim> basis(degree);
  std::vector<double> p(static_cast<std::size_t>(basis.size()));
  basis.evaluate(x, p.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.5, 1.5);
  double sum = 0.0;
  for (const double term : p) sum += unit(rng) * term;
  return sum;
}

template <int Dim>
Eigen::VectorXd values_at(const Points<Dim>& nodes, int degree, unsigned seed) {
  Eigen::VectorXd u(static_cast<Eigen::Index>(nodes.size()));
  for (std::size_t i = 0; i < nodes.size(); ++i) u[static_cast<Eigen::Index>(i)] = poly<Dim>(nodes[i], degree, seed);
  return u;
}

double condition_2(const Eigen::MatrixXd& matrix) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix);
  const auto& s = svd.singularValues();
  return s(0) / s(s.size() - 1);
}

TEST(LsSolver, NamesRoundTripAndBadNamesAreListed) {
  for (const LsSolver solver : {LsSolver::normal_equations, LsSolver::mapped_qr})
    EXPECT_EQ(parse_ls_solver(to_string(solver)), solver);
  EXPECT_STREQ(to_string(LsSolver::mapped_qr), "mapped-qr");
  try {
    (void)parse_ls_solver("qr");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    const std::string what = e.what();
    for (const char* part : {"'qr'", "normal-equations", "mapped-qr"})
      EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

TEST(LeastSquaresFit, BothSolversRecoverAnExactPolynomialUpToDegreeSix) {
  const auto nodes = line(50, 0.0, 1.0);
  for (int degree = 0; degree <= 6; ++degree) {
    const Eigen::VectorXd u = values_at<1>(nodes, degree, 10U + static_cast<unsigned>(degree));
    for (const LsSolver solver : {LsSolver::normal_equations, LsSolver::mapped_qr}) {
      const LeastSquaresFit<1> fit(nodes, degree, solver);
      ASSERT_EQ(fit.status(), FitStatus::ok) << to_string(solver) << " degree " << degree;
      // normal equations lose digits like cond(X) ~ 4e8 at degree 6; QR stays at rounding level
      const double tol = solver == LsSolver::mapped_qr ? 1e-13 : 1e-7;
      for (const double x : {0.0, 0.123, 0.4991, 0.77, 1.0}) {
        const Vec<1> at(x);
        EXPECT_NEAR(fit.evaluate(at, u), poly<1>(at, degree, 10U + static_cast<unsigned>(degree)), tol)
            << to_string(solver) << " degree " << degree << " x " << x;
      }
      EXPECT_NEAR(fit.shape_functions(Vec<1>(0.31)).sum(), 1.0, tol) << to_string(solver);
    }
  }
}

TEST(LeastSquaresFit, RecoversPolynomialsIn2DAnd3D) {
  const auto plate = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {11, 6});
  const auto block = lattice_points<3>(Vec<3>(-1.0, 2.0, 0.5), 0.25, {5, 5, 5});
  for (int degree = 0; degree <= 3; ++degree) {
    for (const LsSolver solver : {LsSolver::normal_equations, LsSolver::mapped_qr}) {
      const double tol = solver == LsSolver::mapped_qr ? 1e-12 : 1e-8;
      const LeastSquaresFit<2> fit2(plate, degree, solver);
      ASSERT_EQ(fit2.status(), FitStatus::ok) << to_string(solver) << " degree " << degree;
      const Vec<2> x2(0.253, 0.123);
      EXPECT_NEAR(fit2.evaluate(x2, values_at<2>(plate, degree, 3U)), poly<2>(x2, degree, 3U), tol)
          << to_string(solver) << " degree " << degree;
      const LeastSquaresFit<3> fit3(block, degree, solver);
      ASSERT_EQ(fit3.status(), FitStatus::ok) << to_string(solver) << " degree " << degree;
      const Vec<3> x3(-0.3, 2.6, 1.1);
      EXPECT_NEAR(fit3.evaluate(x3, values_at<3>(block, degree, 4U)), poly<3>(x3, degree, 4U), 10 * tol)
          << to_string(solver) << " degree " << degree;
    }
  }
}

TEST(LeastSquaresFit, HighDegreeNormalEquationsFailWhereMappedQrStaysWellConditioned) {
  // The paper's setting: a high-degree global fit near the rod's probe x = 0.4995.
  const auto nodes = line(101, 0.49, 0.51);
  const LeastSquaresFit<1> normal(nodes, 15, LsSolver::normal_equations);
  EXPECT_NE(normal.status(), FitStatus::ok);
  EXPECT_GT(normal.condition(), 1e16);  // true value ~3e24; any double estimate is huge
  const LeastSquaresFit<1> mapped(nodes, 15, LsSolver::mapped_qr);
  EXPECT_EQ(mapped.status(), FitStatus::ok);
  EXPECT_LT(mapped.condition(), 20.0);  // 5.46 by numpy.linalg.cond of the Legendre matrix
  EXPECT_NEAR(mapped.condition(), 5.462927528497873, 1e-9);
  // ... and it fits a degree-15 polynomial of the mapped coordinate exactly.
  const auto p15 = [](double x) {
    const double t = (x - 0.5) / 0.01;
    return std::pow(t, 15) - 2.0 * std::pow(t, 7) + t - 0.25;
  };
  Eigen::VectorXd u(101);
  for (int i = 0; i < 101; ++i) u[i] = p15(nodes[static_cast<std::size_t>(i)][0]);
  for (const double x : {0.4991, 0.4995, 0.4997, 0.5093})
    EXPECT_NEAR(mapped.evaluate(Vec<1>(x), u), p15(x), 1e-11) << "x " << x;
  // The raw normal equations are already hopeless at degree 6 on this interval.
  EXPECT_NE(LeastSquaresFit<1>(nodes, 6, LsSolver::normal_equations).status(), FitStatus::ok);
  EXPECT_EQ(LeastSquaresFit<1>(nodes, 20, LsSolver::mapped_qr).status(), FitStatus::ok);
}

TEST(LeastSquaresFit, ReportedConditionMatchesAnIndependentSvd) {
  const auto nodes = line(40, 0.2, 1.3);
  for (int degree = 1; degree <= 5; ++degree) {
    const auto m = degree + 1;
    Eigen::MatrixXd raw(40, m), legendre(40, m);
    const PolynomialBasis<1> basis(degree, BasisKind::legendre);
    for (int i = 0; i < 40; ++i) {
      const double x = nodes[static_cast<std::size_t>(i)][0];
      for (int j = 0; j < m; ++j) raw(i, j) = std::pow(x, j);
      Eigen::VectorXd p(m);
      basis.evaluate(Vec<1>((x - 0.75) / 0.55), p.data());  // the box [0.2, 1.3] onto [-1, 1]
      legendre.row(i) = p.transpose();
    }
    const double c_normal = condition_2(raw.transpose() * raw);
    const double c_mapped = condition_2(legendre);
    const LeastSquaresFit<1> normal(nodes, degree, LsSolver::normal_equations);
    const LeastSquaresFit<1> mapped(nodes, degree, LsSolver::mapped_qr);
    EXPECT_NEAR(normal.condition(), c_normal, 1e-6 * c_normal) << "degree " << degree;
    EXPECT_NEAR(mapped.condition(), c_mapped, 1e-10 * c_mapped) << "degree " << degree;
    EXPECT_GT(normal.condition(), mapped.condition() * mapped.condition()) << "degree " << degree;
  }
}

TEST(LeastSquaresFit, StatusFollowsMaxCondition) {
  const auto nodes = line(30, 0.0, 1.0);
  const LeastSquaresFit<1> fit(nodes, 4, LsSolver::normal_equations);
  ASSERT_EQ(fit.status(), FitStatus::ok);
  const LeastSquaresFit<1> strict(nodes, 4, LsSolver::normal_equations, 0.5 * fit.condition());
  EXPECT_EQ(strict.status(), FitStatus::ill_conditioned);
  EXPECT_EQ(strict.condition(), fit.condition());
  try {
    (void)strict.shape_functions(Vec<1>(0.5));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::numerics);
    const std::string what = e.what();
    for (const char* part : {"ill_conditioned", "normal-equations", "degree-4", "condition number"})
      EXPECT_NE(what.find(part), std::string::npos) << part << " missing from: " << what;
  }
  EXPECT_THROW((void)strict.evaluate(Vec<1>(0.5), Eigen::VectorXd::Zero(30)), Error);
}

TEST(LeastSquaresFit, RankDeficientNodeSetsAreSingular) {
  // All nodes on the line y = 0.2: a 2D linear basis cannot be fitted.
  Points<2> flat;
  for (int i = 0; i < 10; ++i) flat.emplace_back(0.1 * i, 0.2);
  for (const LsSolver solver : {LsSolver::normal_equations, LsSolver::mapped_qr}) {
    const LeastSquaresFit<2> fit(flat, 1, solver);
    EXPECT_EQ(fit.status(), FitStatus::singular) << to_string(solver) << " condition " << fit.condition();
    EXPECT_THROW((void)fit.shape_functions(Vec<2>(0.3, 0.2)), Error);
  }
  // Three distinct abscissae cannot carry a cubic (duplicates do not help).
  const Points<1> repeated{Vec<1>(0.0), Vec<1>(0.5), Vec<1>(1.0), Vec<1>(0.5), Vec<1>(1.0)};
  EXPECT_EQ(LeastSquaresFit<1>(repeated, 3, LsSolver::mapped_qr).status(), FitStatus::singular);
  EXPECT_EQ(LeastSquaresFit<1>(repeated, 2, LsSolver::mapped_qr).status(), FitStatus::ok);
}

TEST(LeastSquaresFit, RejectsInvalidInput) {
  const auto nodes = line(5, 0.0, 1.0);
  try {
    LeastSquaresFit<1> fit(nodes, 5, LsSolver::mapped_qr);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    const std::string what = e.what();
    EXPECT_NE(what.find("5 nodes for 6 basis terms"), std::string::npos) << what;
  }
  EXPECT_THROW(LeastSquaresFit<1>(nodes, -1, LsSolver::mapped_qr), Error);
  EXPECT_THROW(LeastSquaresFit<1>(nodes, 2, LsSolver::mapped_qr, 0.0), Error);
  Points<1> bad = nodes;
  bad[2][0] = std::nan("");
  EXPECT_THROW(LeastSquaresFit<1>(bad, 2, LsSolver::mapped_qr), Error);
  const LeastSquaresFit<1> fit(nodes, 2, LsSolver::mapped_qr);
  EXPECT_EQ(fit.node_count(), 5);
  EXPECT_THROW((void)fit.evaluate(Vec<1>(0.5), Eigen::VectorXd::Zero(4)), Error);
}

}  // namespace
}  // namespace pdmls
