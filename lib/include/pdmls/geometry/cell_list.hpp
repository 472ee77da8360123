#pragma once
/// @file
/// Fixed-radius search over a fixed point set (a uniform grid of cells), with results in a
/// canonical order: the search for queries whose radius is known when the set is built (MLS
/// supports). KdTree serves k-nearest queries and radii that vary per query.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "pdmls/core/error.hpp"
#include "pdmls/core/types.hpp"

namespace pdmls {

/// Points bucketed into cubic cells of side cell_size() >= the side asked for, axis 0 varying
/// fastest, each cell's points in ascending index order. A query of radius r <= cell_size()
/// visits the 2^Dim..3^Dim cells the ball overlaps, so it tests about 3^Dim / (ball volume in
/// cells) times as many points as it finds (2.9 in 2D), however the density varies from place
/// to place: the cost of a kd-tree descent without the tree. Radius queries are inclusive and use
/// the same distance expression as KdTree and a brute-force loop (`(x_j - q).squaredNorm() <= r^2`),
/// so all three find exactly the same sets, and `within()` returns them ascending.
///
/// The grid spans the bounding box of the points. If it would hold more than 4 N + 64 cells
/// (points spread thinly over a large box, e.g. two distant clusters), the side is doubled until
/// it does not: the search stays exact, only slower where cells hold many points.
template <int Dim>
class CellList {
 public:
  /// Throws Error(input) for an empty set, a non-finite point or a cell side that is not
  /// positive and finite.
  CellList(Points<Dim> points, double cell_size) : points_(std::move(points)), cell_(cell_size) {
    require(!points_.empty(), "CellList: the point set is empty");
    require(std::isfinite(cell_) && cell_ > 0.0, "CellList: the cell size must be positive and finite, got {}", cell_);
    Vec<Dim> hi = points_.front();
    origin_ = hi;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      require(points_[i].allFinite(), "CellList: point {} is not finite", i);
      origin_ = origin_.cwiseMin(points_[i]);
      hi = hi.cwiseMax(points_[i]);
    }
    const double limit = 4.0 * static_cast<double>(points_.size()) + 64.0;
    for (;;) {
      double total = 1.0;
      for (int d = 0; d < Dim; ++d) total *= std::floor((hi[d] - origin_[d]) / cell_) + 1.0;
      if (total <= limit) break;
      cell_ *= 2.0;
    }
    int total = 1;
    for (int d = 0; d < Dim; ++d) {
      cells_[d] = static_cast<int>(std::floor((hi[d] - origin_[d]) / cell_)) + 1;
      total *= cells_[d];
    }
    // Counting sort of the points by cell (stable: ascending indices within a cell).
    std::vector<int> cell_of(points_.size());
    start_.assign(static_cast<std::size_t>(total) + 1, 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      int c = 0;
      for (int d = Dim - 1; d >= 0; --d) c = c * cells_[d] + cell_along(d, points_[i][d]);
      cell_of[i] = c;
      ++start_[static_cast<std::size_t>(c) + 1];
    }
    for (int c = 0; c < total; ++c) start_[static_cast<std::size_t>(c) + 1] += start_[static_cast<std::size_t>(c)];
    std::vector<int> next(start_.begin(), start_.end() - 1);
    index_.resize(points_.size());
    sorted_.resize(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const auto k = static_cast<std::size_t>(next[static_cast<std::size_t>(cell_of[i])]++);
      index_[k] = static_cast<int>(i);
      sorted_[k] = points_[i];
    }
  }

  [[nodiscard]] const Points<Dim>& points() const noexcept { return points_; }
  [[nodiscard]] int size() const noexcept { return static_cast<int>(points_.size()); }
  /// The side of the cells actually used (>= the side asked for).
  [[nodiscard]] double cell_size() const noexcept { return cell_; }

  /// Calls `visit(j, squared_distance)` for every point with `|x_j - q| <= r`, in cell order.
  /// Nothing is visited for a non-finite q. Throws Error(input) for a negative or non-finite r.
  template <class Visit>
  void for_each_within(const Vec<Dim>& q, double r, Visit&& visit) const {
    require(std::isfinite(r) && r >= 0.0, "CellList: the radius must be >= 0 and finite, got {}", r);
    if (!q.allFinite()) return;
    std::array<int, Dim> lo{}, hi{};
    for (int d = 0; d < Dim; ++d) {
      // A margin far above rounding and far below any spacing: every point the exact test can
      // accept lies in the range (rounding is monotone, so the cell of q +- r bounds its cell).
      const double margin = r + 1e-12 * (std::abs(q[d]) + r);
      const double first = std::floor((q[d] - margin - origin_[d]) / cell_);
      const double last = std::floor((q[d] + margin - origin_[d]) / cell_);
      if (last < 0.0 || first >= cells_[d]) return;  // the ball misses the grid
      lo[d] = static_cast<int>(std::max(first, 0.0));  // clamped before the cast: no overflow
      hi[d] = static_cast<int>(std::min(last, cells_[d] - 1.0));
    }
    const double r2 = r * r;
    // Along axis 0 the cells of one row are consecutive: one contiguous run of points per row.
    std::array<int, Dim> c = lo;
    for (;;) {
      int row = 0;
      for (int d = Dim - 1; d >= 1; --d) row = row * cells_[d] + c[d];
      row *= cells_[0];
      const int begin = start_[static_cast<std::size_t>(row + lo[0])];
      const int end = start_[static_cast<std::size_t>(row + hi[0]) + 1];
      for (int k = begin; k < end; ++k) {
        const double d2 = (sorted_[static_cast<std::size_t>(k)] - q).squaredNorm();
        if (d2 <= r2) visit(index_[static_cast<std::size_t>(k)], d2);
      }
      int d = 1;
      for (; d < Dim; ++d) {  // next row: odometer over axes 1..Dim-1
        if (++c[d] <= hi[d]) break;
        c[d] = lo[d];
      }
      if (d == Dim) return;
    }
  }

  /// Indices of the points with `|x_j - q| <= r`, ascending, into `out` (cleared first).
  void within(const Vec<Dim>& q, double r, std::vector<int>& out) const {
    out.clear();
    for_each_within(q, r, [&out](int j, double) { out.push_back(j); });
    std::sort(out.begin(), out.end());  // nearly sorted already on lattice-ordered points
  }

 private:
  [[nodiscard]] int cell_along(int d, double x) const {
    return std::clamp(static_cast<int>(std::floor((x - origin_[d]) / cell_)), 0, cells_[d] - 1);
  }

  Points<Dim> points_;
  double cell_;
  Vec<Dim> origin_;
  std::array<int, Dim> cells_{};
  std::vector<int> start_;  ///< CSR over the cells: the points of cell c are index_[start_[c] .. start_[c + 1])
  std::vector<int> index_;  ///< point indices by cell
  Points<Dim> sorted_;      ///< their positions, in the same order (one contiguous run per row of cells)
};

}  // namespace pdmls
