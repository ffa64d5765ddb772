// What making a fibre network costs, and how far random sequential insertion gets: soft-core
// fibres (no overlap test), overlap-free insertion at a moderate phi, and insertion filled to its
// stall (OverlapFreeOptions::keep_when_stalled) for several aspect ratios, whose counter
// phi_reached is the volume fraction where a fibre first found no place in 10^4 attempts (the
// figure docs/fibres.md quotes). Isotropic axes, fixed L, D = 1. Run with OMP_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mesopart/fibres/fibre_generation.hpp"

using namespace mesopart;

namespace {

FibreRecipe rods(double aspect_ratio) {
  FibreRecipe r;
  r.diameter = 1.0;
  r.lengths = LengthDistribution::fixed(aspect_ratio);
  return r;
}

// 10^5 fibres of L/D = 10 at eta = 1.
void BM_SoftCoreFibres(benchmark::State& state) {
  const FibreRecipe r = rods(10.0);
  const double v = r.lengths.mean_volume(1.0);
  const Box box = Box::cube(std::cbrt(1e5 * v / 1.0));
  std::size_t n = 0;
  for (auto _ : state) {
    const FibreSet f = soft_core_fibres(box, r, FibreAmount::of_measure(1.0), 1, 0);
    n = f.size();
    benchmark::DoNotOptimize(f.centre.data());
  }
  state.counters["fibres"] = static_cast<double>(n);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_SoftCoreFibres)->Unit(benchmark::kMillisecond);

// 10^4 overlap-free fibres of L/D = 10 at phi = 0.1.
void BM_OverlapFreeFibres(benchmark::State& state) {
  const FibreRecipe r = rods(10.0);
  const double v = r.lengths.mean_volume(1.0);
  const Box box = Box::cube(std::cbrt(1e4 * v / 0.1));
  std::size_t n = 0;
  for (auto _ : state) {
    const FibreSet f = overlap_free_fibres(box, r, FibreAmount::of_measure(0.1), 1, 0);
    n = f.size();
    benchmark::DoNotOptimize(f.centre.data());
  }
  state.counters["fibres"] = static_cast<double>(n);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_OverlapFreeFibres)->Unit(benchmark::kMillisecond);

// Insertion into a periodic cube 6 L on a side (at least 20 D), asking for phi = 0.8 of the
// densest packing, kept at the stall. Argument: L/D.
void BM_FibreRsaJamming(benchmark::State& state) {
  const double aspect = static_cast<double>(state.range(0));
  const FibreRecipe r = rods(aspect);
  const Box box = Box::cube(std::max(20.0, 6.0 * aspect));
  OverlapFreeOptions options;
  options.keep_when_stalled = true;
  const double phi = 0.8 * spherocylinder_close_packing(aspect);
  double reached = 0.0;
  std::size_t n = 0;
  for (auto _ : state) {
    const FibreSet f = overlap_free_fibres(box, r, FibreAmount::of_measure(phi), 1, 0, options);
    reached = f.total_volume() / box.volume();
    n = f.size();
  }
  state.counters["phi_reached"] = reached;
  state.counters["fibres"] = static_cast<double>(n);
}
BENCHMARK(BM_FibreRsaJamming)
    ->Arg(1)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
