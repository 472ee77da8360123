#include "pdmls/geometry/nearest_neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace pdmls {

double NearestNeighbours::median() const {
  require(!distance.empty(), "NearestNeighbours::median: no points");
  std::vector<double> d = distance;
  const std::size_t mid = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(mid), d.end());
  const double upper = d[mid];
  if (d.size() % 2 == 1) return upper;
  const double lower = *std::max_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

template <int Dim>
NearestNeighbours nearest_neighbours(const KdTree<Dim>& tree) {
  const int n = tree.size();
  require(n >= 2, "nearest_neighbours: needs at least two points, got {}", n);
  NearestNeighbours result;
  result.distance.resize(static_cast<std::size_t>(n));
  result.index.resize(static_cast<std::size_t>(n));
  std::vector<int> index;
  std::vector<double> d2;
  const auto& points = tree.points();
  for (int i = 0; i < n; ++i) {
    tree.nearest(points[static_cast<std::size_t>(i)], 2, index, d2);
    // Usually i itself comes first at distance 0; with a coincident point either may.
    const std::size_t other = index[0] == i ? 1 : 0;
    result.index[static_cast<std::size_t>(i)] = index[other];
    result.distance[static_cast<std::size_t>(i)] = std::sqrt(d2[other]);
    if (d2[other] == 0.0 && result.coincident_first < 0) {
      tree.within(points[static_cast<std::size_t>(i)], 0.0, index);  // every point at exactly x_i, ascending
      result.coincident_first = i;
      result.coincident_second = index[0] == i ? index[1] : index[0];
    }
  }
  return result;
}

template NearestNeighbours nearest_neighbours<1>(const KdTree<1>&);
template NearestNeighbours nearest_neighbours<2>(const KdTree<2>&);
template NearestNeighbours nearest_neighbours<3>(const KdTree<3>&);

}  // namespace pdmls
