#include "pdmls/fit/basis.hpp"

#include "pdmls/core/error.hpp"

namespace pdmls {
namespace {

// Appends every exponent tuple of total degree `total` over axes [axis, Dim), axis `axis`
// taking the highest power first: this is the documented lexicographic order.
template <int Dim>
void append_terms(int total, int axis, std::array<int, Dim>& e, std::vector<std::array<int, Dim>>& out) {
  if (axis == Dim - 1) {
    e[axis] = total;
    out.push_back(e);
    return;
  }
  for (int a = total; a >= 0; --a) {
    e[axis] = a;
    append_terms<Dim>(total - a, axis + 1, e, out);
  }
}

// One-dimensional tables v[a] = f_a(t) (and their derivatives) for a = 0..k.
void monomial_table(double t, int k, double* v, double* dv) {
  v[0] = 1.0;
  if (dv) dv[0] = 0.0;
  for (int a = 1; a <= k; ++a) {
    v[a] = v[a - 1] * t;
    if (dv) dv[a] = a * v[a - 1];
  }
}

// Legendre polynomials by Bonnet's recurrence (n+1) P_{n+1} = (2n+1) t P_n - n P_{n-1},
// derivatives by P'_{n+1} = P'_{n-1} + (2n+1) P_n: both stable on [-1, 1].
void legendre_table(double t, int k, double* v, double* dv) {
  v[0] = 1.0;
  if (dv) dv[0] = 0.0;
  if (k == 0) return;
  v[1] = t;
  if (dv) dv[1] = 1.0;
  for (int n = 1; n < k; ++n) {
    v[n + 1] = ((2 * n + 1) * t * v[n] - n * v[n - 1]) / (n + 1);
    if (dv) dv[n + 1] = dv[n - 1] + (2 * n + 1) * v[n];
  }
}

}  // namespace

template <int Dim>
PolynomialBasis<Dim>::PolynomialBasis(int degree, BasisKind kind) : degree_(degree), kind_(kind) {
  require(degree >= 0 && degree <= max_degree, "PolynomialBasis: degree must be in [0, {}], got {}", max_degree,
          degree);
  std::array<int, Dim> e{};
  for (int total = 0; total <= degree; ++total) append_terms<Dim>(total, 0, e, exponents_);
}

template <int Dim>
void PolynomialBasis<Dim>::evaluate(const Vec<Dim>& z, double* out) const {
  double v[Dim][max_degree + 1];
  for (int d = 0; d < Dim; ++d) {
    if (kind_ == BasisKind::monomial)
      monomial_table(z[d], degree_, v[d], nullptr);
    else
      legendre_table(z[d], degree_, v[d], nullptr);
  }
  const int m = size();
  for (int k = 0; k < m; ++k) {
    const auto& e = exponents_[static_cast<std::size_t>(k)];
    double term = v[0][e[0]];
    for (int d = 1; d < Dim; ++d) term *= v[d][e[d]];
    out[k] = term;
  }
}

template <int Dim>
void PolynomialBasis<Dim>::evaluate_with_gradient(const Vec<Dim>& z, double* p, double* dp) const {
  double v[Dim][max_degree + 1];
  double dv[Dim][max_degree + 1];
  for (int d = 0; d < Dim; ++d) {
    if (kind_ == BasisKind::monomial)
      monomial_table(z[d], degree_, v[d], dv[d]);
    else
      legendre_table(z[d], degree_, v[d], dv[d]);
  }
  const int m = size();
  for (int k = 0; k < m; ++k) {
    const auto& e = exponents_[static_cast<std::size_t>(k)];
    double term = 1.0;
    for (int d = 0; d < Dim; ++d) term *= v[d][e[d]];
    p[k] = term;
    for (int g = 0; g < Dim; ++g) {
      double derivative = dv[g][e[g]];
      for (int d = 0; d < Dim; ++d)
        if (d != g) derivative *= v[d][e[d]];
      dp[g * m + k] = derivative;
    }
  }
}

template class PolynomialBasis<1>;
template class PolynomialBasis<2>;
template class PolynomialBasis<3>;

}  // namespace pdmls
