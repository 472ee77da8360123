#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

// GCC 12 + AVX-512: -Wmaybe-uninitialized false positives inside Eigen's packet code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/mls.hpp"
#include "pdmls/geometry/lattice.hpp"

namespace pdmls {
namespace {

constexpr double kOffset = 1e6;  // nodes far from the origin: the shifted basis must not care

// A random polynomial of total degree <= k in s = (x - origin) / scale, with its gradient in x.
template <int Dim>
struct Polynomial {
  Polynomial(int degree, unsigned seed, Vec<Dim> origin_, double scale_)
      : basis(degree), coefficients(basis.size()), origin(std::move(origin_)), scale(scale_) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (auto& c : coefficients) c = unit(rng);
  }
  [[nodiscard]] double value(const Vec<Dim>& x) const {
    std::vector<double> p(coefficients.size());
    basis.evaluate(((x - origin) / scale).eval(), p.data());
    double u = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) u += coefficients[k] * p[k];
    return u;
  }
  [[nodiscard]] Vec<Dim> gradient(const Vec<Dim>& x) const {
    const auto m = coefficients.size();
    std::vector<double> p(m), dp(m * Dim);
    basis.evaluate_with_gradient(((x - origin) / scale).eval(), p.data(), dp.data());
    Vec<Dim> g = Vec<Dim>::Zero();
    for (int d = 0; d < Dim; ++d)
      for (std::size_t k = 0; k < m; ++k) g[d] += coefficients[k] * dp[static_cast<std::size_t>(d) * m + k];
    return g / scale;
  }
  [[nodiscard]] Eigen::VectorXd at(const Points<Dim>& nodes) const {
    Eigen::VectorXd u(static_cast<Eigen::Index>(nodes.size()));
    for (std::size_t i = 0; i < nodes.size(); ++i) u[static_cast<Eigen::Index>(i)] = value(nodes[i]);
    return u;
  }
  PolynomialBasis<Dim> basis;
  std::vector<double> coefficients;
  Vec<Dim> origin;
  double scale;
};

template <int Dim>
Vec<Dim> constant(double v) {
  return Vec<Dim>::Constant(v);
}

template <int Dim>
Points<Dim> random_cloud(std::mt19937& rng, int count, const Vec<Dim>& low, double side) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Points<Dim> points(static_cast<std::size_t>(count));
  for (auto& p : points)
    for (int d = 0; d < Dim; ++d) p[d] = low[d] + side * unit(rng);
  return points;
}

struct Worst {
  double value = 0.0, sum = 0.0, gradient = 0.0, grad_sum = 0.0, condition = 0.0;
  int checked = 0;
};

// Checks reproduction of `poly` at `query`; returns false (and records nothing) if the fit is not ok.
template <int Dim>
bool check_reproduction(const Mls<Dim>& mls, const Polynomial<Dim>& poly, const Eigen::VectorXd& u,
                        const Vec<Dim>& query, ShapeFunctions<Dim>& sf, Worst& worst) {
  mls.shape_functions(query, sf);
  if (sf.status != FitStatus::ok) return false;
  const double scale = mls.options().radius;
  worst.value = std::max(worst.value, std::abs(sf.value(u) - poly.value(query)));
  worst.sum = std::max(worst.sum, std::abs(sf.phi.sum() - 1.0));
  worst.gradient = std::max(worst.gradient, scale * (sf.gradient(u) - poly.gradient(query)).cwiseAbs().maxCoeff());
  worst.grad_sum = std::max(worst.grad_sum, scale * sf.grad.colwise().sum().cwiseAbs().maxCoeff());
  worst.condition = std::max(worst.condition, sf.condition);
  ++worst.checked;
  return true;
}

// Tolerances: values are O(1); gradient errors are measured times R (so O(1) too).
void expect_reproduced(const Worst& w, double tol, const std::string& what) {
  EXPECT_GT(w.checked, 0) << what;
  EXPECT_LT(w.value, tol) << what << " worst condition " << w.condition;
  EXPECT_LT(w.sum, tol) << what;
  EXPECT_LT(w.gradient, tol) << what << " worst condition " << w.condition;
  EXPECT_LT(w.grad_sum, tol) << what;
}

template <int Dim>
void lattice_reproduction(int per_axis, int degree, const Weight& weight, double radius_in_dx = 3.015) {
  const double dx = 0.1;
  std::array<int, Dim> counts{};
  counts.fill(per_axis);
  const Vec<Dim> first = constant<Dim>(kOffset + 0.05);
  const auto nodes = lattice_points<Dim>(first, dx, counts);
  MlsOptions options;
  options.degree = degree;
  options.weight = weight;
  options.radius = radius_in_dx * dx;
  options.gradients = true;
  const Mls<Dim> mls(nodes, options);
  const Polynomial<Dim> poly(degree, 100U + static_cast<unsigned>(degree), first, dx * per_axis);
  const Eigen::VectorXd u = poly.at(nodes);
  std::mt19937 rng(7U);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ShapeFunctions<Dim> sf;
  Worst worst;
  // Queries anywhere but the outermost cell layer (where the one-sided 3D cubic runs short of
  // neighbours), the first ten of them on nodes.
  const double inner = dx * (per_axis - 3);
  for (int q = 0; q < 200; ++q) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = first[d] + dx + inner * unit(rng);
    if (q < 10) {
      std::size_t node = 0, stride = 1;
      for (int d = 0; d < Dim; ++d, stride *= static_cast<std::size_t>(per_axis))
        node += stride * static_cast<std::size_t>(1 + (q * 7 + d * 3) % (per_axis - 2));
      x = nodes[node];
    }
    ASSERT_TRUE(check_reproduction(mls, poly, u, x, sf, worst))
        << "Dim " << Dim << " degree " << degree << " query " << q << " status " << to_string(sf.status);
  }
  expect_reproduced(worst, 1e-12, "lattice Dim " + std::to_string(Dim) + " degree " + std::to_string(degree) +
                                      " weight " + weight.name());
}

TEST(MlsReproduction, PolynomialsOnLatticesFarFromTheOrigin) {
  for (const Weight weight : {Weight{WeightKind::cubic_spline}, Weight{WeightKind::quartic_spline},
                              Weight{WeightKind::exponential, 0.4}, Weight{WeightKind::exponential_shifted, 0.5}}) {
    for (int degree = 0; degree <= 3; ++degree) {
      lattice_reproduction<1>(40, degree, weight);
      lattice_reproduction<2>(16, degree, weight);
      lattice_reproduction<3>(9, degree, weight);
    }
  }
}

template <int Dim>
void cloud_reproduction(unsigned seed, int count, double radius, int degree) {
  std::mt19937 rng(seed);
  const Vec<Dim> low = constant<Dim>(kOffset);
  const auto nodes = random_cloud<Dim>(rng, count, low, 1.0);
  MlsOptions options;
  options.degree = degree;
  options.radius = radius;
  options.gradients = true;
  const Mls<Dim> mls(nodes, options);
  const Polynomial<Dim> poly(degree, seed + 1U, low, 1.0);
  const Eigen::VectorXd u = poly.at(nodes);
  std::uniform_real_distribution<double> inner(0.1, 0.9);
  ShapeFunctions<Dim> sf;
  Worst worst;
  int not_ok = 0;
  const int queries = 200;
  for (int q = 0; q < queries; ++q) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = low[d] + inner(rng);
    if (!check_reproduction(mls, poly, u, x, sf, worst)) ++not_ok;
    if (sf.status == FitStatus::ok) {
      ASSERT_TRUE(sf.phi.allFinite()) << "seed " << seed;
    }
  }
  EXPECT_LE(not_ok, queries / 20) << "seed " << seed << " Dim " << Dim << " degree " << degree;
  expect_reproduced(worst, 1e-12, "random cloud seed " + std::to_string(seed) + " Dim " + std::to_string(Dim) +
                                      " degree " + std::to_string(degree));
}

TEST(MlsReproduction, PolynomialsOnSeededRandomClouds) {
  for (int degree = 1; degree <= 3; ++degree) {
    for (const unsigned seed : {1U, 2U, 3U}) {
      cloud_reproduction<1>(seed * 10U + 1U, 200, 0.06, degree);
      cloud_reproduction<2>(seed * 10U + 2U, 800, 0.12, degree);
      cloud_reproduction<3>(seed * 10U + 3U, 2000, 0.22, degree);
    }
  }
}

TEST(MlsReproduction, HigherDegreesUseTheGenericKernel) {
  for (const int degree : {4, 5}) {
    lattice_reproduction<1>(40, degree, Weight{}, 5.5);  // a wider support for m = 5, 6
    cloud_reproduction<2>(77U + static_cast<unsigned>(degree), 1500, 0.2, degree);
  }
}

TEST(MlsReproduction, DoesNotDependOnTheRadius) {
  // Any radius that keeps the fit unisolvent reproduces the basis exactly.
  const auto nodes = lattice_points<2>(constant<2>(kOffset), 0.1, {16, 16});
  const Polynomial<2> poly(2, 5U, constant<2>(kOffset), 1.5);
  const Eigen::VectorXd u = poly.at(nodes);
  for (const double factor : {1.6, 2.2, 3.015, 4.5, 6.0}) {
    MlsOptions options;
    options.degree = 2;
    options.radius = factor * 0.1;
    options.gradients = true;
    const Mls<2> mls(nodes, options);
    ShapeFunctions<2> sf;
    Worst worst;
    for (const Vec<2>& offset : {Vec<2>(0.73, 0.81), Vec<2>(0.5, 0.5), Vec<2>(0.55, 0.95), Vec<2>(0.91, 0.64)})
      ASSERT_TRUE(check_reproduction(mls, poly, u, (constant<2>(kOffset) + offset).eval(), sf, worst))
          << "radius " << factor << " dx: " << to_string(sf.status);
    expect_reproduced(worst, 1e-12, "radius " + std::to_string(factor) + " dx");
  }
}

TEST(Mls, ShapeFunctionsAreInvariantUnderUniformScaling) {
  // Scaling nodes, query and radius together leaves z_i, hence phi, unchanged; grad scales by 1/s.
  std::mt19937 rng(2024U);
  const auto base = random_cloud<2>(rng, 300, Vec<2>(0.0, 0.0), 1.0);
  const Vec<2> x(0.47, 0.52);
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.15;
  options.gradients = true;
  const auto reference = Mls<2>(base, options).shape_functions(x);
  for (const double s : {1e-3, 7.0, 1e4}) {
    Points<2> scaled = base;
    for (auto& p : scaled) p *= s;
    MlsOptions scaled_options = options;
    scaled_options.radius = options.radius * s;
    const auto sf = Mls<2>(scaled, scaled_options).shape_functions((x * s).eval());
    ASSERT_EQ(sf.index, reference.index) << "scale " << s;
    EXPECT_LT((sf.phi - reference.phi).cwiseAbs().maxCoeff(), 1e-12) << "scale " << s;
    EXPECT_LT((sf.grad * s - reference.grad).cwiseAbs().maxCoeff(), 1e-10) << "scale " << s;
  }
}

// The moment matrix rebuilt here from its definition, to check the reported condition numbers.
template <int Dim>
Eigen::MatrixXd moment_matrix(const Points<Dim>& nodes, const Vec<Dim>& x, const MlsOptions& options) {
  const PolynomialBasis<Dim> basis(options.degree);
  const auto m = basis.size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd p(m);
  for (const auto& node : nodes) {
    const double r = (node - x).norm();
    if (r > options.radius) continue;
    basis.evaluate(((node - x) / options.radius).eval(), p.data());
    A += options.weight(r / options.radius) * p * p.transpose();
  }
  return A;
}

double condition_1(const Eigen::MatrixXd& A) {
  return A.cwiseAbs().colwise().sum().maxCoeff() * A.inverse().cwiseAbs().colwise().sum().maxCoeff();
}

double condition_2(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  return svd.singularValues()(0) / svd.singularValues()(A.rows() - 1);
}

TEST(Mls, ReportedConditionIsThe1NormOrAfterTheSvdThe2Norm) {
  const auto nodes = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {12, 12});
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.3015;
  options.gradients = true;
  const Vec<2> x(0.53, 0.61);
  const Eigen::MatrixXd A = moment_matrix<2>(nodes, x, options);
  const double c1 = condition_1(A), c2 = condition_2(A);
  ASSERT_LT(c2, 0.9 * c1);  // so that a max_condition between them is meaningful

  const auto cholesky = Mls<2>(nodes, options).shape_functions(x);
  EXPECT_NEAR(cholesky.condition, c1, 1e-10 * c1);
  // Between the two: the 1-norm cannot prove the fit ok, the SVD runs and finds it ok.
  options.max_condition = 0.5 * (c1 + c2);
  const auto svd = Mls<2>(nodes, options).shape_functions(x);
  EXPECT_EQ(svd.status, FitStatus::ok);
  EXPECT_NEAR(svd.condition, c2, 1e-10 * c2);
  EXPECT_LT((svd.phi - cholesky.phi).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((svd.grad - cholesky.grad).cwiseAbs().maxCoeff(), 1e-11);
  // Below the 2-norm condition the same point is ill-conditioned.
  options.max_condition = 0.5 * c2;
  ShapeFunctions<2> ill;
  Mls<2>(nodes, options).shape_functions(x, ill);
  EXPECT_EQ(ill.status, FitStatus::ill_conditioned);
  EXPECT_NEAR(ill.condition, c2, 1e-10 * c2);
}

TEST(Mls, ReportedConditionMatchesAnIndependentMomentMatrixIn1D2D3D) {
  std::mt19937 rng(8U);
  for (int degree = 1; degree <= 3; ++degree) {
    MlsOptions options;
    options.degree = degree;
    options.weight = Weight{WeightKind::quartic_spline};
    options.radius = 0.25;
    const auto n1 = random_cloud<1>(rng, 100, constant<1>(kOffset), 1.0);
    const auto n2 = random_cloud<2>(rng, 600, constant<2>(kOffset), 1.0);
    const auto n3 = random_cloud<3>(rng, 1500, constant<3>(kOffset), 1.0);
    const Vec<1> x1 = constant<1>(kOffset + 0.5);
    const Vec<2> x2 = constant<2>(kOffset + 0.5);
    const Vec<3> x3 = constant<3>(kOffset + 0.5);
    const double c1 = condition_1(moment_matrix<1>(n1, x1, options));
    const double c2 = condition_1(moment_matrix<2>(n2, x2, options));
    const double c3 = condition_1(moment_matrix<3>(n3, x3, options));
    EXPECT_NEAR(Mls<1>(n1, options).shape_functions(x1).condition, c1, 1e-9 * c1) << "degree " << degree;
    EXPECT_NEAR(Mls<2>(n2, options).shape_functions(x2).condition, c2, 1e-9 * c2) << "degree " << degree;
    EXPECT_NEAR(Mls<3>(n3, options).shape_functions(x3).condition, c3, 1e-9 * c3) << "degree " << degree;
  }
}

TEST(Mls, ConditionOfTheScaledMomentMatrixIsModerate) {
  // The shifted, scaled basis keeps cond(A) small on the paper's lattices whatever dx is.
  for (const double dx : {1e-3, 1.0}) {
    MlsOptions options;
    options.radius = 3.015 * dx;
    for (int degree = 1; degree <= 3; ++degree) {
      options.degree = degree;
      const Mls<1> rod(lattice_points<1>(Vec<1>(dx / 2), dx, {1000}), options);
      const auto sf1 = rod.shape_functions(Vec<1>(0.4991 / 1e-3 * dx));
      EXPECT_LT(sf1.condition, 1e4) << "1D degree " << degree << " dx " << dx;
      const Mls<2> plate(centred_lattice_points<2>(dx, {100, 50}), options);
      const auto sf2 = plate.shape_functions(Vec<2>(0.253 / 0.01 * dx, 0.123 / 0.01 * dx));
      EXPECT_LT(sf2.condition, 1e4) << "2D degree " << degree << " dx " << dx;
    }
  }
}

TEST(Mls, TooFewNeighboursCountsOnlyNonzeroWeights) {
  MlsOptions options;
  options.degree = 3;  // m = 4
  options.radius = 1.5;
  const Mls<1> sparse(Points<1>{Vec<1>(0.0), Vec<1>(1.0), Vec<1>(2.0)}, options);
  ShapeFunctions<1> sf;
  sparse.shape_functions(Vec<1>(1.0), sf);
  EXPECT_EQ(sf.status, FitStatus::too_few_neighbours);
  EXPECT_EQ(sf.neighbours, 3);
  // Nodes at exactly |x_i - x| = R are in the support but a spline gives them w = 0.
  options.radius = 2.0;
  const Mls<1> lattice(lattice_points<1>(Vec<1>(0.0), 1.0, {9}), options);
  lattice.shape_functions(Vec<1>(4.0), sf);
  EXPECT_EQ(sf.index.size(), 5U);
  EXPECT_EQ(sf.neighbours, 3);
  EXPECT_EQ(sf.status, FitStatus::too_few_neighbours);
  // The truncated exponential does not vanish at d = 1: the same nodes count.
  options.weight = Weight{WeightKind::exponential, 0.5};
  const Mls<1> jump(lattice_points<1>(Vec<1>(0.0), 1.0, {9}), options);
  jump.shape_functions(Vec<1>(4.0), sf);
  EXPECT_EQ(sf.neighbours, 5);
  EXPECT_EQ(sf.status, FitStatus::ok);
  EXPECT_NEAR(sf.phi.sum(), 1.0, 1e-13);
}

TEST(Mls, NonFiniteQueryHasNoNeighbours) {
  MlsOptions options;
  options.radius = 0.5;
  const Mls<2> mls(lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {10, 10}), options);
  ShapeFunctions<2> sf;
  mls.shape_functions(Vec<2>(std::numeric_limits<double>::quiet_NaN(), 0.3), sf);
  EXPECT_EQ(sf.status, FitStatus::too_few_neighbours);
  EXPECT_TRUE(sf.index.empty());
}

Points<2> on_line(int count, const Vec<2>& start, const Vec<2>& direction) {
  Points<2> points;
  for (int i = 0; i < count; ++i) points.emplace_back(start + 0.05 * i * direction);
  return points;
}

TEST(Mls, CollinearNodesWithALinearBasisIn2DAreSingular) {
  MlsOptions options;
  options.degree = 1;
  options.radius = 0.3;
  ShapeFunctions<2> sf;
  for (const Vec<2>& direction : {Vec<2>(1.0, 0.0), Vec<2>(0.6, 0.8), Vec<2>(0.9, 0.3).normalized()}) {
    const Mls<2> mls(on_line(20, Vec<2>(kOffset + 0.1, 0.2), direction), options);
    for (const double t : {0.21, 0.5, 0.77}) {
      const Vec<2> on = Vec<2>(kOffset + 0.1, 0.2) + t * direction;
      mls.shape_functions(on, sf);
      EXPECT_GE(sf.neighbours, 3);
      EXPECT_EQ(sf.status, FitStatus::singular) << "direction " << direction.transpose() << " t " << t
                                                << " condition " << sf.condition;
      const Vec<2> off = on + 0.05 * Vec<2>(-direction[1], direction[0]);
      mls.shape_functions(off, sf);
      EXPECT_EQ(sf.status, FitStatus::singular) << "off the line, direction " << direction.transpose();
    }
  }
}

TEST(Mls, NodesOnACircleWithAQuadraticBasisAreSingular) {
  Points<2> circle;
  for (int i = 0; i < 24; ++i) {
    const double a = 2.0 * M_PI * i / 24.0;
    circle.emplace_back(0.3 * std::cos(a), 0.3 * std::sin(a));
  }
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.5;
  const Mls<2> mls(circle, options);
  ShapeFunctions<2> sf;
  mls.shape_functions(Vec<2>(0.05, -0.02), sf);
  EXPECT_EQ(sf.neighbours, 24);
  EXPECT_EQ(sf.status, FitStatus::singular) << "condition " << sf.condition;
  options.degree = 1;  // a line does not pass through them all
  Mls<2>(circle, options).shape_functions(Vec<2>(0.05, -0.02), sf);
  EXPECT_EQ(sf.status, FitStatus::ok);
}

TEST(Mls, NearlyCollinearNodesAreIllConditionedNotSingular) {
  // Alternate nodes 1e-5 R off a line: full rank, cond(A) ~ 1 / (1e-5)^2 = 1e10.
  Points<2> nodes;
  for (int i = 0; i < 20; ++i) nodes.emplace_back(0.05 * i, (i % 2 == 0 ? 1.0 : -1.0) * 3e-6);
  MlsOptions options;
  options.degree = 1;
  options.radius = 0.3;
  options.max_condition = 1e9;
  ShapeFunctions<2> sf;
  Mls<2>(nodes, options).shape_functions(Vec<2>(0.5, 0.0), sf);
  EXPECT_EQ(sf.status, FitStatus::ill_conditioned) << "condition " << sf.condition;
  EXPECT_GT(sf.condition, 1e9);
  EXPECT_LT(sf.condition, 1e13);
  options.max_condition = 1e13;
  Mls<2>(nodes, options).shape_functions(Vec<2>(0.5, 0.0), sf);
  EXPECT_EQ(sf.status, FitStatus::ok) << "condition " << sf.condition;
  EXPECT_NEAR(sf.phi.sum(), 1.0, 1e-6);
}

TEST(Mls, ThrowingOverloadReportsTheQueryAndTheDiagnostics) {
  MlsOptions options;
  options.degree = 1;
  options.radius = 0.3;
  const Mls<2> mls(on_line(20, Vec<2>(0.0, 0.0), Vec<2>(1.0, 0.0)), options);
  try {
    (void)mls.shape_functions(Vec<2>(0.375, 0.125));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::numerics);
    const std::string what = e.what();
    for (const char* part : {"0.375", "0.125", "singular", "basis terms", "condition"})
      EXPECT_NE(what.find(part), std::string::npos) << part << " missing from: " << what;
  }
  options.degree = 3;
  const Mls<1> few(Points<1>{Vec<1>(0.0), Vec<1>(0.1)}, options);
  try {
    (void)few.shape_functions(Vec<1>(0.05));
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::numerics);
    const std::string what = e.what();
    EXPECT_NE(what.find("too_few_neighbours"), std::string::npos) << what;
    EXPECT_NE(what.find("2 of 2 nodes"), std::string::npos) << what;
    EXPECT_NE(what.find("for 4 basis terms"), std::string::npos) << what;
  }
  EXPECT_NO_THROW((void)Mls<1>(lattice_points<1>(Vec<1>(0.0), 0.1, {10}), options).shape_functions(Vec<1>(0.45)));
}

TEST(Mls, NeverNonFiniteWithStatusOk) {
  // Degenerate and near-degenerate clouds: every ok fit must have finite phi summing to 1.
  std::mt19937 rng(99U);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int ok = 0, not_ok = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double flatness = std::pow(10.0, -2.0 - 0.25 * trial);  // down to 1e-17
    Points<2> nodes;
    for (int i = 0; i < 30; ++i) nodes.emplace_back(unit(rng), flatness * (unit(rng) - 0.5));
    if (trial % 3 == 0) nodes.resize(4 + trial % 7);  // and a few very small sets
    MlsOptions options;
    options.degree = 1 + trial % 3;
    options.radius = 0.2 + unit(rng);
    options.gradients = true;
    options.max_condition = trial % 2 == 0 ? 1e12 : 1e300;
    const Mls<2> mls(nodes, options);
    ShapeFunctions<2> sf;
    for (int q = 0; q < 20; ++q) {
      mls.shape_functions(Vec<2>(unit(rng), flatness * (unit(rng) - 0.5)), sf);
      if (sf.status != FitStatus::ok) {
        ++not_ok;
        continue;
      }
      ++ok;
      ASSERT_TRUE(sf.phi.allFinite()) << "trial " << trial << " query " << q;
      ASSERT_TRUE(sf.grad.allFinite()) << "trial " << trial << " query " << q;
      ASSERT_TRUE(std::isfinite(sf.condition) && sf.condition <= options.max_condition) << "trial " << trial;
      ASSERT_NEAR(sf.phi.sum(), 1.0, 1e-3) << "trial " << trial << " condition " << sf.condition;
    }
  }
  EXPECT_GT(ok, 50);
  EXPECT_GT(not_ok, 50);
}

TEST(Mls, GradientsAreEmptyUnlessRequested) {
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.35;
  const auto nodes = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {10, 10});
  const auto plain = Mls<2>(nodes, options).shape_functions(Vec<2>(0.44, 0.46));
  EXPECT_EQ(plain.grad.rows(), 0);
  EXPECT_THROW((void)plain.gradient(Eigen::VectorXd::Zero(100)), Error);
  options.gradients = true;
  const auto with = Mls<2>(nodes, options).shape_functions(Vec<2>(0.44, 0.46));
  EXPECT_EQ(with.grad.rows(), static_cast<Eigen::Index>(with.index.size()));
  EXPECT_EQ(with.phi, plain.phi);
  EXPECT_THROW((void)with.value(Eigen::VectorXd::Zero(10)), Error);  // too short for the support
}

// A displacement-like field in the DOF layout (u_x, u_y interleaved): the vector fit is the
// fit of each component, and a quadratic basis reproduces a quadratic field.
TEST(Mls, VectorValueIsTheFitOfEachComponent) {
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.3015;
  const auto nodes = lattice_points<2>(Vec<2>(kOffset, -kOffset), 0.1, {12, 9});
  const Mls<2> mls(nodes, options);
  const Polynomial<2> px(2, 41U, nodes[0], 1.0), py(2, 42U, nodes[0], 1.0);
  const Eigen::VectorXd ux = px.at(nodes), uy = py.at(nodes);
  Dofs u(2 * ux.size());
  for (Eigen::Index i = 0; i < ux.size(); ++i) u.segment<2>(2 * i) << ux[i], uy[i];
  for (const Vec<2>& x : {Vec<2>(kOffset + 0.53, -kOffset + 0.41), Vec<2>(kOffset + 0.02, -kOffset + 0.79)}) {
    const auto sf = mls.shape_functions(x);
    const Vec<2> v = sf.vector_value(u);
    EXPECT_EQ(v[0], sf.value(ux));
    EXPECT_EQ(v[1], sf.value(uy));
    EXPECT_NEAR(v[0], px.value(x), 1e-12);
    EXPECT_NEAR(v[1], py.value(x), 1e-12);
  }
  const auto sf = mls.shape_functions(Vec<2>(kOffset + 0.5, -kOffset + 0.5));
  EXPECT_THROW((void)sf.vector_value(u.head(10)), Error);
}

TEST(ShapeFunctions, BuffersAreReusedAndCopiesOwnTheirStorage) {
  MlsOptions options;
  options.degree = 1;
  options.radius = 0.25;
  options.gradients = true;
  const auto nodes = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {10, 10});
  const Mls<2> mls(nodes, options);
  const Eigen::VectorXd u = Polynomial<2>(1, 3U, Vec<2>(0.0, 0.0), 1.0).at(nodes);
  ShapeFunctions<2> sf;
  mls.shape_functions(Vec<2>(0.45, 0.45), sf);  // interior: large support
  const double* storage = sf.phi.data();
  const auto interior = sf.index.size();
  mls.shape_functions(Vec<2>(0.0, 0.0), sf);  // corner: smaller support, same storage
  EXPECT_LT(sf.index.size(), interior);
  EXPECT_EQ(sf.phi.size(), static_cast<Eigen::Index>(sf.index.size()));
  EXPECT_EQ(sf.phi.data(), storage);
  mls.shape_functions(Vec<2>(0.45, 0.45), sf);
  EXPECT_EQ(sf.phi.data(), storage);

  const ShapeFunctions<2> copy = sf;  // copy owns its own storage
  EXPECT_NE(copy.phi.data(), sf.phi.data());
  EXPECT_EQ(copy.phi, sf.phi);
  EXPECT_EQ(copy.grad, sf.grad);
  const double before = copy.value(u);
  mls.shape_functions(Vec<2>(0.0, 0.9), sf);  // refilling the original leaves the copy alone
  EXPECT_EQ(copy.value(u), before);
  ShapeFunctions<2> moved = std::move(sf);
  EXPECT_EQ(sf.phi.size(), 0);  // NOLINT(bugprone-use-after-move): documented moved-from state
  EXPECT_NEAR(moved.value(u), u[90], 1e-12);
  ShapeFunctions<2> assigned;
  assigned = copy;
  EXPECT_EQ(assigned.phi, copy.phi);
  EXPECT_NE(assigned.phi.data(), copy.phi.data());
  assigned = std::move(moved);
  EXPECT_NEAR(assigned.value(u), u[90], 1e-12);
  EXPECT_EQ(assigned.grad.rows(), static_cast<Eigen::Index>(assigned.index.size()));
}

TEST(Mls, ConcurrentQueriesMatchSerialOnes) {
  // The const query is called from several threads at once (fixed and generic kernels).
  for (const int degree : {2, 5}) {
    MlsOptions options;
    options.degree = degree;
    options.radius = 0.45;
    options.gradients = true;
    const auto nodes = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {20, 20});
    const Mls<2> mls(nodes, options);
    const Eigen::VectorXd u = Polynomial<2>(degree, 9U, Vec<2>(0.0, 0.0), 2.0).at(nodes);
    std::vector<Vec<2>> queries;
    std::mt19937 rng(5U);
    std::uniform_real_distribution<double> unit(0.3, 1.6);
    for (int q = 0; q < 400; ++q) queries.emplace_back(unit(rng), unit(rng));
    std::vector<double> serial(queries.size()), parallel(queries.size());
    ShapeFunctions<2> sf;
    for (std::size_t q = 0; q < queries.size(); ++q) {
      mls.shape_functions(queries[q], sf);
      serial[q] = sf.value(u);
    }
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        ShapeFunctions<2> local;
        for (std::size_t q = static_cast<std::size_t>(t); q < queries.size(); q += 4) {
          mls.shape_functions(queries[q], local);
          parallel[q] = local.value(u);
        }
      });
    }
    for (auto& thread : threads) thread.join();
    EXPECT_EQ(serial, parallel) << "degree " << degree;
  }
}

TEST(Mls, RejectsInvalidOptionsAndNodes) {
  MlsOptions options;
  options.radius = 0.3;
  const auto nodes = lattice_points<1>(Vec<1>(0.0), 0.1, {10});
  EXPECT_THROW(Mls<1>(Points<1>{}, options), Error);
  MlsOptions bad = options;
  bad.radius = 0.0;
  EXPECT_THROW(Mls<1>(nodes, bad), Error);
  bad.radius = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Mls<1>(nodes, bad), Error);
  bad = options;
  bad.degree = -1;
  EXPECT_THROW(Mls<1>(nodes, bad), Error);
  bad = options;
  bad.weight = Weight{WeightKind::exponential, -0.4};
  EXPECT_THROW(Mls<1>(nodes, bad), Error);
  bad = options;
  bad.max_condition = 0.0;
  EXPECT_THROW(Mls<1>(nodes, bad), Error);
  Points<1> with_nan = nodes;
  with_nan[3][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    Mls<1> mls(with_nan, options);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_NE(std::string(e.what()).find("node 3"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// Leave-one-out

TEST(LeaveOneOut, ClosedFormEqualsExplicitRefits) {
  std::mt19937 rng(31U);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Points<1> nodes;
  for (int i = 0; i < 14; ++i) nodes.emplace_back(kOffset + 0.1 * (i + jitter(rng)));
  Eigen::VectorXd y(14);
  for (int i = 0; i < 14; ++i) y[i] = std::sin(7.0 * (nodes[static_cast<std::size_t>(i)][0] - kOffset));
  for (const int degree : {1, 2, 3}) {
    for (const Weight weight : {Weight{WeightKind::cubic_spline}, Weight{WeightKind::quartic_spline},
                                Weight{WeightKind::exponential, 0.5}, Weight{WeightKind::exponential_shifted, 0.3}}) {
      MlsOptions options;
      options.degree = degree;
      options.radius = degree < 3 ? 0.45 : 0.6;  // a cubic needs 4 nodes once node i is left out
      options.weight = weight;
      const Mls<1> mls(nodes, options);
      const LeaveOneOut loo = leave_one_out(mls, y);
      ASSERT_EQ(loo.status, FitStatus::ok) << "degree " << degree;
      double sum_squares = 0.0;
      for (int i = 0; i < 14; ++i) {
        Points<1> others;
        Eigen::VectorXd y_others(13);
        for (int j = 0; j < 14; ++j) {
          if (j == i) continue;
          y_others[static_cast<Eigen::Index>(others.size())] = y[j];
          others.push_back(nodes[static_cast<std::size_t>(j)]);
        }
        const auto refit = Mls<1>(others, options).shape_functions(nodes[static_cast<std::size_t>(i)]);
        const double explicit_residual = y[i] - refit.value(y_others);
        EXPECT_NEAR(loo.residual[i], explicit_residual, 1e-9 * (1.0 + std::abs(explicit_residual)))
            << "node " << i << " degree " << degree << " weight " << weight.name();
        sum_squares += explicit_residual * explicit_residual;
      }
      EXPECT_NEAR(loo.rms, std::sqrt(sum_squares / 14), 1e-9);
      EXPECT_GT(loo.rms, 1e-3);  // sin is not reproduced: the residuals are real
    }
  }
}

TEST(LeaveOneOut, NearlyInterpolatingFitsEqualExplicitRefitsToo) {
  // The paper's Sec. 5 data with a narrow exponential weight: at the end nodes the fit nearly
  // interpolates (1 - Phi_ii ~ 2e-11 at x = 2), where the closed form alone loses most digits.
  Points<1> nodes;
  Eigen::VectorXd y(41);
  for (int i = 0; i < 41; ++i) {
    const double x = 0.05 * i;
    nodes.emplace_back(x);
    y[i] = (std::pow(x * x - 1.0, 3) + 0.5) * std::sin(2.0 * x);
  }
  MlsOptions options;
  options.degree = 2;
  options.radius = 3.015 * 0.05;
  options.weight = Weight{WeightKind::exponential, 0.2};
  const LeaveOneOut loo = leave_one_out(Mls<1>(nodes, options), y);
  ASSERT_EQ(loo.status, FitStatus::ok);
  for (int i = 0; i < 41; ++i) {
    Points<1> others = nodes;
    others.erase(others.begin() + i);
    Eigen::VectorXd y_others(40);
    y_others << y.head(i), y.tail(40 - i);
    const double explicit_residual = y[i] - Mls<1>(others, options).shape_functions(nodes[static_cast<std::size_t>(i)]).value(y_others);
    EXPECT_NEAR(loo.residual[i], explicit_residual, 1e-9 * (1.0 + std::abs(explicit_residual))) << "node " << i;
  }
}

TEST(LeaveOneOut, VanishesForReproducedPolynomials) {
  const auto nodes = lattice_points<2>(Vec<2>(0.0, 0.0), 0.1, {12, 12});
  MlsOptions options;
  options.degree = 2;
  options.radius = 0.3015;
  const Mls<2> mls(nodes, options);
  const LeaveOneOut loo = leave_one_out(mls, Polynomial<2>(2, 4U, Vec<2>(0.0, 0.0), 1.0).at(nodes));
  EXPECT_EQ(loo.status, FitStatus::ok);
  EXPECT_LT(loo.residual.cwiseAbs().maxCoeff(), 1e-11);
}

TEST(LeaveOneOut, FlagsNodesThatDecideTheirOwnFit) {
  // Node 0 has one neighbour: a linear fit through two nodes interpolates, Phi_0(x_0) = 1.
  // Node 5 has none: too few neighbours. The rest are ok.
  // Nodes 0 and 1 only see each other: a linear fit through two nodes interpolates, so
  // Phi_i(x_i) = 1. Node 7 sees nobody: too few neighbours. Nodes 2..6 are ok.
  const Points<1> nodes{Vec<1>(0.0), Vec<1>(1.0), Vec<1>(3.0), Vec<1>(3.6),
                        Vec<1>(4.2), Vec<1>(4.8), Vec<1>(5.4), Vec<1>(20.0)};
  MlsOptions options;
  options.degree = 1;
  options.radius = 1.5;
  const Mls<1> mls(nodes, options);
  Eigen::VectorXd y(8);
  y << 1.0, 2.0, 0.5, 3.0, 1.0, 2.5, -1.0, 7.0;
  LeaveOneOut loo = leave_one_out(mls, y);
  EXPECT_EQ(loo.status, FitStatus::too_few_neighbours);
  EXPECT_EQ(loo.worst_node, 7);
  for (const int i : {0, 1, 7}) EXPECT_TRUE(std::isnan(loo.residual[i])) << "node " << i;
  for (int i = 2; i <= 6; ++i) EXPECT_TRUE(std::isfinite(loo.residual[i])) << "node " << i;
  EXPECT_NEAR(loo.rms, std::sqrt(loo.residual.segment(2, 5).squaredNorm() / 5.0), 1e-14);
  // Without the isolated node the worst is the self-deciding node 0 (the first of 0 and 1).
  const Mls<1> seven(Points<1>(nodes.begin(), nodes.end() - 1), options);
  loo = leave_one_out(seven, y.head(7));
  EXPECT_EQ(loo.status, FitStatus::singular);
  EXPECT_EQ(loo.worst_node, 0);
  EXPECT_THROW((void)leave_one_out(seven, y), Error);
}

}  // namespace
}  // namespace pdmls
