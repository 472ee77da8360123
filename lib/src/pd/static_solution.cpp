#include "pdmls/pd/static_solution.hpp"

#include <cmath>

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>

#include "pdmls/core/error.hpp"
#include "pdmls/pd/stiffness.hpp"

namespace pdmls {
namespace {

template <int Dim>
Vec<Dim> centroid(const Points<Dim>& points) {
  Vec<Dim> c = Vec<Dim>::Zero();
  for (const auto& x : points) c += x;
  return c / static_cast<double>(points.size());
}

// A = V K(u) + s C C^T with K = -d forces / du and s the mean diagonal of V K; the rows and
// columns of fixed DOFs hold s alone (du = 0 there). `patch`: the DOFs where C is nonzero. Returns s.
template <int Dim>
double assemble(const Body<Dim>& body, const Dofs& u, const Eigen::VectorXd& volume, const Eigen::MatrixXd& C,
                const std::vector<Eigen::Index>& patch, Eigen::SparseMatrix<double>& A) {
  const Eigen::SparseMatrix<double> J = tangent_stiffness(body, u);
  auto fixed = [&](Eigen::Index dof) { return body.is_fixed(static_cast<int>(dof / Dim)); };
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(J.nonZeros()) + patch.size() * patch.size());
  double diagonal = 0.0;
  for (Eigen::Index k = 0; k < J.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(J, k); it; ++it) {
      if (fixed(it.row()) || fixed(it.col())) continue;
      entries.emplace_back(it.row(), it.col(), -volume[it.row()] * it.value());
      if (it.row() == it.col()) diagonal -= volume[it.row()] * it.value();
    }
  const double s = diagonal / static_cast<double>(J.rows());
  for (Eigen::Index k = 0; k < J.rows(); ++k)
    if (fixed(k)) entries.emplace_back(k, k, s);
  for (Eigen::Index a : patch)
    for (Eigen::Index b : patch) entries.emplace_back(a, b, s * C.row(a).dot(C.row(b)));
  A.resize(J.rows(), J.cols());
  A.setFromTriplets(entries.begin(), entries.end());
  return s;
}

}  // namespace

template <int Dim>
Eigen::MatrixXd rigid_body_modes(const Points<Dim>& points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  require(n > 0, "rigid_body_modes: no points");
  const Vec<Dim> c = centroid(points);
  constexpr int rotations = Dim * (Dim - 1) / 2;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(Dim * n, Dim + rotations);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec<Dim> r = points[i] - c;
    for (int d = 0; d < Dim; ++d) R(Dim * i + d, d) = 1.0;
    int col = Dim;
    for (int a = 0; a < Dim; ++a)
      for (int b = a + 1; b < Dim; ++b, ++col) {  // rotation in the (a, b) plane
        R(Dim * i + a, col) = -r[b];
        R(Dim * i + b, col) = r[a];
      }
  }
  for (Eigen::Index k = 0; k < R.cols(); ++k) {
    const double norm = R.col(k).norm();
    require(norm > 0.0, "rigid_body_modes: all points coincide, rotation mode {} is undefined", k - Dim);
    R.col(k) /= norm;
  }
  return R;
}

template <int Dim>
StaticSolution solve_static(const Body<Dim>& body, const StaticOptions& opt) {
  require(opt.max_iterations > 0, "solve_static: max_iterations must be positive, got {}", opt.max_iterations);
  require(opt.tol > 0.0 && std::isfinite(opt.tol), "solve_static: tol must be positive, got {}", opt.tol);
  const double load = body.body_force().norm();
  require(load > 0.0, "solve_static: the load (body force) is zero");
  const Eigen::Index n = body.dofs();
  Eigen::VectorXd volume(n);  // V per DOF
  for (int i = 0; i < body.size(); ++i) volume.template segment<Dim>(Dim * i).setConstant(body.volumes()[i]);
  const Dofs weighted_load = volume.cwiseProduct(body.body_force());

  bool free = true;
  for (int i = 0; i < body.size() && free; ++i) free = !body.is_fixed(i);
  StaticSolution s;
  Eigen::MatrixXd R(n, 0), C(n, 0);
  if (free) {
    R = rigid_body_modes(body.points());
    s.rigid_modes = static_cast<int>(R.cols());
    s.load_imbalance = (R.transpose() * weighted_load).cwiseAbs().maxCoeff() / weighted_load.norm();
    require(s.load_imbalance <= 1e-9,
            "solve_static: the load on a free body is not self-equilibrated (|R^T V b| / ||V b|| = {:.3g}): "
            "no static solution",
            s.load_imbalance);
    C = Eigen::MatrixXd::Zero(n, R.cols());  // the rows of R at the points near the centroid
    const Vec<Dim> c = centroid(body.points());
    for (int i = 0; i < body.size(); ++i)
      if ((body.points()[i] - c).norm() <= body.horizon())
        C.template middleRows<Dim>(Dim * i) = R.template middleRows<Dim>(Dim * i);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C.transpose() * R);
    require(svd.singularValues().minCoeff() > 1e-8 * svd.singularValues().maxCoeff(),
            "solve_static: the points within one horizon of the centroid do not fix the {} rigid-body modes",
            R.cols());
  }
  std::vector<Eigen::Index> patch;  // DOFs where C has a nonzero row
  for (Eigen::Index k = 0; k < n; ++k)
    if (C.cols() > 0 && C.row(k).squaredNorm() > 0.0) patch.push_back(k);

  s.u = Dofs::Zero(n);
  Dofs f;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt;
  for (int step = 0;; ++step) {
    body.forces(s.u, f);
    s.residual = f.norm() / load;
    if (!std::isfinite(s.residual)) fail_numerics("solve_static: residual is not finite after {} Newton steps", step);
    s.residual_history.push_back(s.residual);
    s.converged = s.residual < opt.tol;
    if (s.converged || step == opt.max_iterations) break;

    Eigen::SparseMatrix<double> A;
    const double scale = assemble(body, s.u, volume, C, patch, A);
    if (step == 0) llt.analyzePattern(A);  // the same pattern every step: order once
    llt.factorize(A);
    if (llt.info() != Eigen::Success)
      fail_numerics("solve_static: the stiffness is not positive definite at Newton step {} "
                    "(a point or a part of the body is held by no bond)", step);
    const Dofs penalty = scale * (C * (C.transpose() * s.u));
    const Dofs du = llt.solve(volume.cwiseProduct(f) - penalty);
    if (!du.allFinite()) fail_numerics("solve_static: the Cholesky solve at Newton step {} is not finite", step);
    s.u += du;
    s.iterations = step + 1;
  }
  if (free) {
    s.constraint_force = (C * (C.transpose() * s.u)).norm() / weighted_load.norm();
    if (s.u.norm() > 0.0) s.rigid_content = (R.transpose() * s.u).norm() / s.u.norm();
  }
  return s;
}

template Eigen::MatrixXd rigid_body_modes<1>(const Points<1>&);
template Eigen::MatrixXd rigid_body_modes<2>(const Points<2>&);
template Eigen::MatrixXd rigid_body_modes<3>(const Points<3>&);
template StaticSolution solve_static<1>(const Body<1>&, const StaticOptions&);
template StaticSolution solve_static<2>(const Body<2>&, const StaticOptions&);
template StaticSolution solve_static<3>(const Body<3>&, const StaticOptions&);

}  // namespace pdmls
