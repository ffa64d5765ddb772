// What spatial sorting buys: a neighbour-list build plus a simple pair sum over the list for
// 10^5 particles at random positions, in random array order versus Morton-sorted order. Same
// positions, same pairs, same arithmetic; only the memory access pattern differs. Also the
// cost of computing and applying the sort order itself. Run single-core figures with
// OMP_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "mesopart/core/random.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/spatial_sort.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

constexpr double kPackingFraction = 0.40;  // number density 6 phi / pi for unit diameter
constexpr double kCutoff = 1.5;
constexpr double kSkin = 0.3;

// Uniform random positions (an ideal gas: ~18.7 neighbours within r_c + skin), added in
// random order, so array neighbours are spatial strangers unless sorted.
System make_random_system(std::size_t n, bool sorted) {
  const double density = 6.0 * kPackingFraction / std::numbers::pi;
  System system;
  system.box = Box::cube(std::cbrt(static_cast<double>(n) / density));
  CounterRng rng(11, StreamId::lattice_jitter, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 u{rng.uniform(), rng.uniform(), rng.uniform()};
    system.particles.add(hadamard(u, system.box.lengths()), {}, 1.0, 0.5, 0,
                         static_cast<std::int64_t>(k));
  }
  if (sorted) spatial_sort(system.particles, system.box, kCutoff + kSkin);
  return system;
}

// A soft repulsion (rc^2 - r^2)^2 over the half list with Newton's third law: it reads x_j
// and writes f_j for every listed pair, which is where the access pattern matters.
double pair_sum(ParticleData& p, const NeighborList& list) {
  constexpr double rc2 = kCutoff * kCutoff;
  p.zero_forces();
  double energy = 0.0;
  for (std::size_t i = 0; i < list.rows(); ++i) {
    const Vec3 xi = p.x[i];
    Vec3 fi{};
    for (const std::uint32_t j : list.neighbors(i)) {
      const Vec3 d = xi - p.x[j];
      const double r2 = norm2(d);
      if (r2 >= rc2) continue;
      const double w = rc2 - r2;
      energy += w * w;
      const Vec3 fij = (4.0 * w) * d;
      fi += fij;
      p.f[j] -= fij;
    }
    p.f[i] += fi;
  }
  return energy;
}

void BM_ListBuildAndPairSum(benchmark::State& state, bool sorted) {
  System system = make_random_system(static_cast<std::size_t>(state.range(0)), sorted);
  ForceEvaluator forces(NeighborList(kSkin, NeighborStorage::half));
  const NeighborList& list = forces.list();
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  for (auto _ : state) {
    forces.rebuild(system);  // sort_every = 0: ghosts (width r_c + skin) and list, no sort
    benchmark::DoNotOptimize(pair_sum(system.particles, list));
    forces.fold_forces(system.particles);
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<double>(system.particles.n_local());
  state.counters["s_per_particle"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["pairs_per_particle"] = static_cast<double>(list.n_pairs()) / n;
}
BENCHMARK_CAPTURE(BM_ListBuildAndPairSum, unsorted, false)
    ->Arg(100'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ListBuildAndPairSum, sorted, true)
    ->Arg(100'000)
    ->Unit(benchmark::kMillisecond);

// The pair sum alone on a prebuilt list: the part repeated every step between rebuilds.
void BM_PairSumOnly(benchmark::State& state, bool sorted) {
  System system = make_random_system(static_cast<std::size_t>(state.range(0)), sorted);
  ForceEvaluator forces(NeighborList(kSkin, NeighborStorage::half));
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  forces.rebuild(system);
  const NeighborList& list = forces.list();
  for (auto _ : state) {
    benchmark::DoNotOptimize(pair_sum(system.particles, list));
    benchmark::ClobberMemory();
  }
  state.counters["s_per_particle"] = benchmark::Counter(
      static_cast<double>(system.particles.n_local()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_PairSumOnly, unsorted, false)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PairSumOnly, sorted, true)->Arg(100'000)->Unit(benchmark::kMillisecond);

// The price of sorting: order computation plus permute_local, on an unsorted system.
void BM_SpatialSort(benchmark::State& state) {
  const System original = make_random_system(static_cast<std::size_t>(state.range(0)), false);
  for (auto _ : state) {
    state.PauseTiming();
    ParticleData p = original.particles;
    state.ResumeTiming();
    spatial_sort(p, original.box, kCutoff + kSkin);
    benchmark::DoNotOptimize(p.x.data());
  }
}
BENCHMARK(BM_SpatialSort)->Arg(100'000)->Unit(benchmark::kMillisecond);

}  // namespace
