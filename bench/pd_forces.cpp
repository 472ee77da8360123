// Body<3>::forces on the LAMMPS comparison's bars (issue 8), one core: the kernel alone.
//
//   build/bin/pdmls_bench --benchmark_filter=Forces
//
// Bars of nx x ny x nz simple-cubic points, dx = 1 mm, delta = 3.015 dx (122 bonds in the bulk),
// no surface correction, displaced by a uniform stretch of 1e-3 plus noise; with and without
// LAMMPS's contact force. items_per_second is ordered bonds per second (1e9 / ns per bond).

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "pdmls/scenes/bar.hpp"

namespace {

using namespace pdmls;

void BM_Forces3DBar(benchmark::State& state) {
  omp_set_num_threads(1);
  BarScene bar;
  bar.counts = {static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(1))};
  bar.contact = state.range(2) != 0;
  const Body<3> body = bar.body();
  Dofs u = bar.centred_stretch(body.points(), 1e-3), f;
  for (Eigen::Index k = 0; k < u.size(); ++k) u[k] += 1e-8 * std::sin(static_cast<double>(k));
  for (auto _ : state) {
    body.forces(u, f);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations() * body.bond_count());
}
BENCHMARK(BM_Forces3DBar)
    ->ArgNames({"nx", "ny", "contact"})
    ->Args({100, 10, 0})
    ->Args({100, 10, 1})
    ->Args({200, 20, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
