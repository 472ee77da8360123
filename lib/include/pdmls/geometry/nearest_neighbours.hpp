#pragma once
/// @file
/// Each point's nearest other point: the node spacing of a scattered point set, and
/// coincident points (two nodes at the same position) found on the way.

#include <vector>

#include "pdmls/geometry/kd_tree.hpp"

namespace pdmls {

struct NearestNeighbours {
  std::vector<double> distance;  ///< |x_i - x_j| to the nearest other point j, per point
  std::vector<int> index;        ///< that j, per point
  /// The first pair of coincident points: `first` is the lowest index that shares its
  /// position with another point, `second` the lowest such other index; -1 if all differ.
  int coincident_first = -1, coincident_second = -1;

  /// Median of `distance` (mean of the two middle values for an even count): the node
  /// spacing h of a lattice, and a robust one of a scattered set (a few clustered or
  /// isolated nodes do not move it).
  [[nodiscard]] double median() const;
};

/// Nearest other point of every point of `tree` (kd-tree k = 2 search). Throws Error(input)
/// for fewer than two points.
template <int Dim>
[[nodiscard]] NearestNeighbours nearest_neighbours(const KdTree<Dim>& tree);

}  // namespace pdmls
