// Kernel benchmarks for the soft-sphere benchmark system (r^-50, packing fraction 0.40,
// r_c = 1.5 sigma, skin 0.3): the PairInteraction<InversePower> force loop on a prebuilt
// neighbour list (full and half storage), and the neighbour-list build from N = 10^3 to 10^6,
// reported per particle so that O(N) shows as a flat line. Run single-core figures with
// OMP_NUM_THREADS=1 (scripts/bench does); see docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "mesopart/core/random.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/spatial_sort.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

constexpr double kPackingFraction = 0.40;
constexpr double kCutoff = 1.5;
constexpr double kSkin = 0.3;

// A fluid-like configuration: a cube of c^3 fcc cells, c = round((n/4)^(1/3)) as in
// bench/peers/soft_spheres.lmp (so N = 4 c^3: 864, 10976, 97556, 1000188), at number density
// 6 phi / pi, each site moved by a Gaussian of 0.1 sigma per axis (about 16 neighbours within
// r_c + skin; an ideal fluid of this density would have 18.7, the equilibrated r^-50 fluid
// about as many), sorted along a Morton curve as Simulation does (the ghosts are the force
// evaluator's to build).
System make_fluid(std::size_t n_target) {
  const double density = 6.0 * kPackingFraction / std::numbers::pi;
  const double cells = std::round(std::cbrt(static_cast<double>(n_target) / 4.0));
  const auto n = static_cast<std::size_t>(4.0 * cells * cells * cells);
  System system;
  system.box = Box::cube(cells * std::cbrt(4.0 / density));
  system.species.add({"A", 1.0, 0.5});
  const std::vector<Vec3> sites = lattice_for_count(LatticeType::fcc, n, system.box);
  CounterRng rng(7, StreamId::lattice_jitter, 0);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const Vec3 x = sites[k] + Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.1;
    system.particles.add(x, {}, 1.0, 0.5, 0, static_cast<std::int64_t>(k + 1));
  }
  spatial_sort(system.particles, system.box, kCutoff + kSkin);
  return system;
}

// Periodic ghosts (width r_c + skin) and the list, built through the force evaluator as
// Simulation builds them.
ForceEvaluator make_evaluator(System& system, NeighborStorage storage) {
  ForceEvaluator forces(NeighborList(kSkin, storage));
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  forces.rebuild(system);
  return forces;
}

// Force evaluation only (no energy/virial), as on most MD steps. With the half list the
// ghost forces are folded back as Simulation does.
void BM_InversePower50Forces(benchmark::State& state, NeighborStorage storage) {
  System system = make_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_evaluator(system, storage);
  const NeighborList& list = forces.list();
  PairInteraction<InversePower> pair(
      PairTable<InversePower::Params>(1, InversePower::make(1.0, 1.0, 50.0, kCutoff, true)));
  const ForceFlags flags{};
  for (auto _ : state) {
    forces.compute(system, flags, pair);  // forces zeroed, the loop, a half list's ghosts folded
    benchmark::DoNotOptimize(system.particles.f.data());
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<double>(system.particles.n_local());
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["listed_pairs_per_s"] = benchmark::Counter(
      static_cast<double>(list.n_pairs()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["list_entries_per_particle"] = static_cast<double>(list.n_pairs()) / n;
  state.counters["N"] = n;
}
BENCHMARK_CAPTURE(BM_InversePower50Forces, full, NeighborStorage::full)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_InversePower50Forces, half, NeighborStorage::half)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Unit(benchmark::kMillisecond);

// Neighbour-list build from binned ghosts (the list's own cell grid included; the ghost
// exchange is not). seconds_per_particle flat in N = O(N).
void BM_NeighborListBuild(benchmark::State& state, NeighborStorage storage) {
  System system = make_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_evaluator(system, storage);  // the ghosts; the list is timed
  NeighborList& list = forces.list();
  for (auto _ : state) {
    list.build(system.particles, system.box);
    benchmark::DoNotOptimize(list.flat().data());
  }
  const auto n = static_cast<double>(system.particles.n_local());
  state.counters["s_per_particle"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["list_entries_per_particle"] = static_cast<double>(list.n_pairs()) / n;
  state.counters["N"] = n;
}
BENCHMARK_CAPTURE(BM_NeighborListBuild, full, NeighborStorage::full)
    ->RangeMultiplier(10)
    ->Range(1'000, 1'000'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NeighborListBuild, half, NeighborStorage::half)
    ->RangeMultiplier(10)
    ->Range(1'000, 1'000'000)
    ->Unit(benchmark::kMillisecond);

// Ghost exchange + list build + spatial sort: what a rebuild step of Simulation costs beyond
// the forces.
void BM_GhostsAndListRebuild(benchmark::State& state) {
  System system = make_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces(NeighborList(kSkin, NeighborStorage::full));
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  forces.set_sort_every(1);
  const NeighborList& list = forces.list();
  for (auto _ : state) {
    forces.rebuild(system);  // ghosts dropped, spatial sort, Comm::build, list build
    benchmark::DoNotOptimize(list.flat().data());
  }
  state.counters["s_per_particle"] = benchmark::Counter(
      static_cast<double>(system.particles.n_local()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GhostsAndListRebuild)
    ->RangeMultiplier(10)
    ->Range(1'000, 1'000'000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
