#pragma once
/// @file
/// Regular lattices: the point sets of the PD scenes.

#include <array>

#include "pdmls/core/types.hpp"

namespace pdmls {

/// Points of a regular lattice of spacing `dx`: the first point at `first`, `counts[d]`
/// points along axis d, axis 0 varying fastest (point index = i0 + n0 * (i1 + n1 * i2)).
template <int Dim>
Points<Dim> lattice_points(const Vec<Dim>& first, double dx, const std::array<int, Dim>& counts);

/// A regular grid: `counts[d]` points from `first[d]` to `last[d]` inclusive along axis d
/// (`first[d] + k (last[d] - first[d]) / (counts[d] - 1)`; a single point sits at first[d]),
/// axis 0 varying fastest as in lattice_points. Throws Error(input) for a count below 1.
template <int Dim>
Points<Dim> grid_points(const Vec<Dim>& first, const Vec<Dim>& last, const std::array<int, Dim>& counts);

/// A lattice of `counts[d]` cells of size `dx` centred on the origin: cell centres at
/// `-counts[d] dx / 2 + dx / 2 + i dx` (the plate of the paper's Sec. 4.3).
template <int Dim>
Points<Dim> centred_lattice_points(double dx, const std::array<int, Dim>& counts);

}  // namespace pdmls
