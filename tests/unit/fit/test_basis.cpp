#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/basis.hpp"

namespace pdmls {
namespace {

long binomial(int n, int k) {
  long r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

TEST(PolynomialBasis, TermCountIsBinomialKPlusDimChooseDim) {
  for (int k = 0; k <= 8; ++k) {
    EXPECT_EQ(PolynomialBasis<1>(k).size(), binomial(k + 1, 1)) << "degree " << k;
    EXPECT_EQ(PolynomialBasis<2>(k).size(), binomial(k + 2, 2)) << "degree " << k;
    EXPECT_EQ(PolynomialBasis<3>(k).size(), binomial(k + 3, 3)) << "degree " << k;
  }
  EXPECT_EQ(PolynomialBasis<1>(20, BasisKind::legendre).size(), 21);
  EXPECT_EQ(PolynomialBasis<3>(3).size(), 20);
}

TEST(PolynomialBasis, OrderIsConstantThenLinearThenByDegreeAxisZeroHighest) {
  using E2 = std::array<int, 2>;
  const std::vector<E2> two{{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2},
                            {3, 0}, {2, 1}, {1, 2}, {0, 3}};
  EXPECT_EQ(PolynomialBasis<2>(3).exponents(), two);
  using E3 = std::array<int, 3>;
  const std::vector<E3> three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0},
                              {1, 1, 0}, {1, 0, 1}, {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};
  EXPECT_EQ(PolynomialBasis<3>(2).exponents(), three);
  const auto one = PolynomialBasis<1>(4).exponents();
  for (int a = 0; a <= 4; ++a) EXPECT_EQ(one[static_cast<std::size_t>(a)][0], a);
}

TEST(PolynomialBasis, ValuesOfTermsMatchTheirExponents) {
  const PolynomialBasis<3> basis(3);
  const Vec<3> z(0.3, -0.7, 1.9);
  std::vector<double> p(static_cast<std::size_t>(basis.size()));
  basis.evaluate(z, p.data());
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_DOUBLE_EQ(p[1], 0.3);
  EXPECT_DOUBLE_EQ(p[2], -0.7);
  EXPECT_DOUBLE_EQ(p[3], 1.9);
  for (int k = 0; k < basis.size(); ++k) {
    const auto& e = basis.exponents()[static_cast<std::size_t>(k)];
    EXPECT_NEAR(p[static_cast<std::size_t>(k)],
                std::pow(z[0], e[0]) * std::pow(z[1], e[1]) * std::pow(z[2], e[2]), 1e-15)
        << "term " << k;
  }
}

TEST(PolynomialBasis, LegendreMatchesKnownPolynomials) {
  const PolynomialBasis<1> basis(20, BasisKind::legendre);
  std::vector<double> p(21);
  for (const double t : {-1.0, -0.6, 0.0, 0.25, 0.8, 1.0}) {
    basis.evaluate(Vec<1>(t), p.data());
    EXPECT_DOUBLE_EQ(p[0], 1.0);
    EXPECT_DOUBLE_EQ(p[1], t);
    EXPECT_NEAR(p[2], (3 * t * t - 1) / 2, 1e-15) << "t = " << t;
    EXPECT_NEAR(p[3], (5 * t * t * t - 3 * t) / 2, 1e-15) << "t = " << t;
    EXPECT_NEAR(p[4], (35 * std::pow(t, 4) - 30 * t * t + 3) / 8, 1e-15) << "t = " << t;
    EXPECT_NEAR(p[5], (63 * std::pow(t, 5) - 70 * std::pow(t, 3) + 15 * t) / 8, 1e-15) << "t = " << t;
  }
  basis.evaluate(Vec<1>(1.0), p.data());
  EXPECT_NEAR(p[20], 1.0, 1e-14);
  basis.evaluate(Vec<1>(-1.0), p.data());
  EXPECT_NEAR(p[19], -1.0, 1e-14);
  // scipy.special.eval_legendre(n, t)
  struct Ref {
    int n;
    double t, value;
  };
  for (const Ref r : {Ref{7, 0.3, -0.2240729812499999}, Ref{12, -0.77, 0.0005391702450588398},
                      Ref{20, 0.3, 0.18028715947998047}, Ref{20, -0.77, 0.14948826389399533},
                      Ref{20, 0.95, 0.2639311229711057}}) {
    basis.evaluate(Vec<1>(r.t), p.data());
    EXPECT_NEAR(p[static_cast<std::size_t>(r.n)], r.value, 1e-14) << "P_" << r.n << "(" << r.t << ")";
  }
}

TEST(PolynomialBasis, LegendreIsAProductAcrossAxes) {
  const PolynomialBasis<2> basis2(3, BasisKind::legendre);
  const PolynomialBasis<1> basis1(3, BasisKind::legendre);
  const Vec<2> z(0.4, -0.35);
  std::vector<double> p(10), px(4), py(4);
  basis2.evaluate(z, p.data());
  basis1.evaluate(Vec<1>(z[0]), px.data());
  basis1.evaluate(Vec<1>(z[1]), py.data());
  for (int k = 0; k < basis2.size(); ++k) {
    const auto& e = basis2.exponents()[static_cast<std::size_t>(k)];
    EXPECT_NEAR(p[static_cast<std::size_t>(k)],
                px[static_cast<std::size_t>(e[0])] * py[static_cast<std::size_t>(e[1])], 1e-15);
  }
}

template <int Dim>
void expect_gradient_matches_central_differences(BasisKind kind, int degree, unsigned seed) {
  const PolynomialBasis<Dim> basis(degree, kind);
  const auto m = static_cast<std::size_t>(basis.size());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-0.9, 0.9);
  std::vector<double> p(m), dp(m * Dim), pp(m), pm(m), p_only(m);
  for (int trial = 0; trial < 20; ++trial) {
    Vec<Dim> z;
    for (int d = 0; d < Dim; ++d) z[d] = unit(rng);
    basis.evaluate_with_gradient(z, p.data(), dp.data());
    basis.evaluate(z, p_only.data());
    for (std::size_t k = 0; k < m; ++k) ASSERT_EQ(p[k], p_only[k]) << "seed " << seed;
    const double h = 1e-6;
    for (int g = 0; g < Dim; ++g) {
      Vec<Dim> zp = z, zm = z;
      zp[g] += h;
      zm[g] -= h;
      basis.evaluate(zp, pp.data());
      basis.evaluate(zm, pm.data());
      for (std::size_t k = 0; k < m; ++k) {
        const double fd = (pp[k] - pm[k]) / (2 * h);
        ASSERT_NEAR(dp[static_cast<std::size_t>(g) * m + k], fd, 1e-7 * (1 + std::abs(fd)))
            << "seed " << seed << " Dim " << Dim << " degree " << degree << " term " << k << " axis " << g;
      }
    }
  }
}

TEST(PolynomialBasis, GradientMatchesCentralDifferences) {
  for (const BasisKind kind : {BasisKind::monomial, BasisKind::legendre}) {
    expect_gradient_matches_central_differences<1>(kind, 12, 1U);
    expect_gradient_matches_central_differences<2>(kind, 4, 2U);
    expect_gradient_matches_central_differences<3>(kind, 3, 3U);
  }
}

TEST(PolynomialBasis, MonomialsAtTheOriginAreUnitVectors) {
  // What the shifted MLS relies on: p(0) = e_0 and dp/dz_d(0) = e_{1+d}.
  const PolynomialBasis<3> basis(3);
  std::vector<double> p(20), dp(60);
  basis.evaluate_with_gradient(Vec<3>::Zero(), p.data(), dp.data());
  for (int k = 0; k < 20; ++k) EXPECT_EQ(p[static_cast<std::size_t>(k)], k == 0 ? 1.0 : 0.0);
  for (int g = 0; g < 3; ++g)
    for (int k = 0; k < 20; ++k) EXPECT_EQ(dp[static_cast<std::size_t>(g * 20 + k)], k == 1 + g ? 1.0 : 0.0);
}

TEST(PolynomialBasis, LegendreLowTermsAreOneAndTheCoordinates) {
  const PolynomialBasis<2> basis(3, BasisKind::legendre);
  std::vector<double> p(10);
  basis.evaluate(Vec<2>(0.3, -0.8), p.data());
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], 0.3);
  EXPECT_EQ(p[2], -0.8);
  basis.evaluate(Vec<2>::Zero(), p.data());
  EXPECT_EQ(p[3], -0.5);  // P_2(0): Legendre terms do not vanish at the origin
}

TEST(PolynomialBasis, RejectsDegreesOutOfRange) {
  EXPECT_THROW(PolynomialBasis<1>(-1), Error);
  EXPECT_THROW(PolynomialBasis<2>(PolynomialBasis<2>::max_degree + 1), Error);
  try {
    PolynomialBasis<3> basis(-2);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pdmls
