#pragma once
/// @file
/// Radius search over a fixed point set (nanoflann kd-tree), with results in a canonical order.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <nanoflann.hpp>

#include "pdmls/core/error.hpp"
#include "pdmls/core/types.hpp"

namespace pdmls {

/// A kd-tree over points it owns. Radius queries are inclusive (`|x_j - q| <= r`) and
/// the distance test is the same expression as a brute-force loop, so both find exactly
/// the same sets; `within()` returns indices in ascending order, so sums over neighbours
/// do not depend on the tree's internal layout.
template <int Dim>
class KdTree {
 public:
  explicit KdTree(Points<Dim> points, int leaf_size = 16) : data_(make(std::move(points), leaf_size)) {}

  [[nodiscard]] const Points<Dim>& points() const noexcept { return data_->points; }
  [[nodiscard]] int size() const noexcept { return static_cast<int>(data_->points.size()); }

  /// Calls `visit(j, squared_distance)` for every point with `|x_j - q| <= r`, in tree order.
  template <class Visit>
  void for_each_within(const Vec<Dim>& q, double r, Visit&& visit) const {
    const double r2 = r * r;
    Collector<Visit> collector{q, r2, data_->points, visit};
    data_->tree.radiusSearchCustomCallback(q.data(), collector, nanoflann::SearchParams(32, 0.0F, false));
  }

  /// The min(k, size()) points nearest to `q`, nearest first, into `index` and their squared
  /// distances into `squared_distance` (both resized). Among equally distant points the
  /// choice is the tree's, fixed for a given point set.
  void nearest(const Vec<Dim>& q, int k, std::vector<int>& index, std::vector<double>& squared_distance) const {
    require(k > 0, "KdTree::nearest: k must be positive, got {}", k);
    const auto want = static_cast<std::size_t>(std::min(k, size()));
    std::vector<std::uint32_t> found(want);
    squared_distance.resize(want);
    const auto n = data_->tree.knnSearch(q.data(), want, found.data(), squared_distance.data());
    squared_distance.resize(n);
    index.assign(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(n));
  }

  /// Indices of the points with `|x_j - q| <= r`, ascending, into `out` (cleared first).
  void within(const Vec<Dim>& q, double r, std::vector<int>& out) const {
    out.clear();
    for_each_within(q, r, [&out](int j, double) { out.push_back(j); });
    std::sort(out.begin(), out.end());
  }

 private:
  struct Adaptor {
    const Points<Dim>* points;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
    [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*points)[i][d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor,
                                                   Dim, std::uint32_t>;
  struct Data {
    Data(Points<Dim> p, int leaf_size)
        : points(std::move(p)), adaptor{&points},
          tree(Dim, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(leaf_size))) {}
    Points<Dim> points;
    Adaptor adaptor;
    Tree tree;
  };

  static std::unique_ptr<Data> make(Points<Dim> points, int leaf_size) {
    require(leaf_size > 0, "KdTree: leaf size must be positive, got {}", leaf_size);
    return std::make_unique<Data>(std::move(points), leaf_size);
  }

  // nanoflann's leaf test is strict (`dist < worstDist()`), so the tree is asked for a
  // slightly larger ball and the exact inclusive test is made here on the caller's points.
  template <class Visit>
  struct Collector {
    const Vec<Dim>& q;
    double r2;
    const Points<Dim>& points;
    Visit& visit;
    [[nodiscard]] std::size_t size() const { return 0; }
    [[nodiscard]] bool full() const { return true; }
    [[nodiscard]] double worstDist() const { return r2 * (1.0 + 1e-12) + 1e-300; }
    bool addPoint(double, std::uint32_t j) {
      const double d2 = (points[j] - q).squaredNorm();
      if (d2 <= r2) visit(static_cast<int>(j), d2);
      return true;
    }
  };

  std::unique_ptr<Data> data_;
};

}  // namespace pdmls
