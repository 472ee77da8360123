#include "pdmls/fit/nodal_weights.hpp"

#include <limits>

#include "pdmls/core/error.hpp"

namespace pdmls {

template <int Dim>
NodalWeights nearest_node_weights(const Points<Dim>& nodes, const Vec<Dim>& x) {
  require(!nodes.empty(), "nearest_node_weights: no nodes");
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int j = 0; j < static_cast<int>(nodes.size()); ++j) {
    const double d = (nodes[j] - x).squaredNorm();
    if (d < best_distance) {
      best = j;
      best_distance = d;
    }
  }
  return {{best}, Eigen::VectorXd::Ones(1), 1, 1.0, FitStatus::ok};
}

template <int Dim>
NodalWeights mls_weights(const Mls<Dim>& mls, const Vec<Dim>& x) {
  ShapeFunctions<Dim> sf;
  mls.shape_functions(x, sf);
  NodalWeights w{sf.index, Eigen::VectorXd(), sf.neighbours, sf.condition, sf.status};
  if (sf.status == FitStatus::ok) w.weight = sf.phi;
  return w;
}

template <int Dim>
std::vector<int> window_nodes(const Points<Dim>& nodes, const Vec<Dim>& x, double radius) {
  std::vector<int> window;
  for (int j = 0; j < static_cast<int>(nodes.size()); ++j)
    if ((nodes[j] - x).norm() <= radius) window.push_back(j);
  return window;
}

template <int Dim>
NodalWeights least_squares_weights(const Points<Dim>& nodes, const std::vector<int>& window, const Vec<Dim>& x,
                                   int degree, LsSolver solver) {
  Points<Dim> pts;
  for (int j : window) {
    require(j >= 0 && j < static_cast<int>(nodes.size()), "least_squares_weights: node {} outside [0, {})", j,
            nodes.size());
    pts.push_back(nodes[j]);
  }
  const LeastSquaresFit<Dim> ls(pts, degree, solver);
  NodalWeights w{window, Eigen::VectorXd(), static_cast<long>(window.size()), ls.condition(), ls.status()};
  if (ls.status() == FitStatus::ok) w.weight = ls.shape_functions(x);
  return w;
}

#define PDMLS_NODAL_WEIGHTS(D)                                                                       \
  template NodalWeights nearest_node_weights<D>(const Points<D>&, const Vec<D>&);                 \
  template NodalWeights mls_weights<D>(const Mls<D>&, const Vec<D>&);                            \
  template std::vector<int> window_nodes<D>(const Points<D>&, const Vec<D>&, double);            \
  template NodalWeights least_squares_weights<D>(const Points<D>&, const std::vector<int>&, const Vec<D>&, int, \
                                                 LsSolver);
PDMLS_NODAL_WEIGHTS(1)
PDMLS_NODAL_WEIGHTS(2)
PDMLS_NODAL_WEIGHTS(3)
#undef PDMLS_NODAL_WEIGHTS

}  // namespace pdmls
