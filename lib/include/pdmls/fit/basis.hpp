#pragma once
/// @file
/// Complete polynomial bases of total degree <= k in Dim variables.

#include <array>
#include <vector>

#include "pdmls/core/types.hpp"

namespace pdmls {

/// How the terms of a basis are built from the (already shifted and scaled) coordinate z.
enum class BasisKind {
  monomial,  ///< z^a: 1, z0, z1, z0^2, z0 z1, z1^2, ... (MLS; the paper's LS on raw x)
  legendre,  ///< products of Legendre polynomials P_a(z0) P_b(z1) ...: well conditioned on [-1, 1]
};

/// The m = C(k + Dim, Dim) terms of total degree <= k, ordered by total degree, then
/// lexicographically with axis 0 highest (1D: 1, z, z^2, ...; 2D: 1, z0, z1, z0^2, z0 z1, z1^2).
/// Term 0 is the constant and terms 1..Dim are z0..z(Dim-1), for either kind. For monomials
/// every other term and its gradient vanish at z = 0, so the value and the gradient of a fitted
/// polynomial at z = 0 are its coefficients 0 and 1..Dim (what MLS relies on); Legendre terms
/// do not vanish there (P_2(0) = -1/2), so this shortcut holds for monomials only.
template <int Dim>
class PolynomialBasis {
 public:
  /// Highest degree accepted: evaluation keeps its per-axis tables on the stack.
  static constexpr int max_degree = 32;

  /// 0 <= `degree` <= max_degree; throws Error(input) otherwise.
  explicit PolynomialBasis(int degree, BasisKind kind = BasisKind::monomial);

  [[nodiscard]] int degree() const noexcept { return degree_; }
  [[nodiscard]] BasisKind kind() const noexcept { return kind_; }
  /// Number of terms m.
  [[nodiscard]] int size() const noexcept { return static_cast<int>(exponents_.size()); }
  /// Exponent tuple of each term.
  [[nodiscard]] const std::vector<std::array<int, Dim>>& exponents() const noexcept { return exponents_; }

  /// p(z) into `out[0..m)`. Allocation-free.
  void evaluate(const Vec<Dim>& z, double* out) const;
  /// p(z) into `p[0..m)` and dp/dz_d into `dp[d * m + k]`. Allocation-free.
  void evaluate_with_gradient(const Vec<Dim>& z, double* p, double* dp) const;

 private:
  int degree_;
  BasisKind kind_;
  std::vector<std::array<int, Dim>> exponents_;
};

}  // namespace pdmls
