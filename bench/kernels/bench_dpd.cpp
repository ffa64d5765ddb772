// DPD pair-loop benchmarks at the Groot-Warren water state (rho = 3, r_c = 1, skin 0.3,
// N = 24,000 by default): DpdThermostat (F^D + F^R) against the same loop without the random
// term (a benchmark-only variant), so that the share of time spent on random numbers is
// known; the Philox draw alone per in-range pair; and the conservative PairInteraction
// <DpdConservative> loop, which pair style "dpd" runs beside the thermostat, against all three
// terms fused in one DpdThermostat pass. Single-core figures: OMP_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <cmath>

#include "mesopart/core/random.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/spatial_sort.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

constexpr double kDensity = 3.0;
constexpr double kCutoff = 1.0;
constexpr double kSkin = 0.3;
constexpr double kGamma = 4.5;
constexpr double kKT = 1.0;
constexpr double kRepulsion = 25.0;

// Uniformly random positions (an a = 25 DPD fluid at rho = 3 is nearly structureless at this
// scale: the same ~12.6 neighbours within r_c), Maxwell-Boltzmann velocities at kT, Morton
// sorted as Simulation does (the ghosts are the force evaluator's to build).
System make_dpd_fluid(std::size_t n) {
  System system;
  system.box = Box::cube(std::cbrt(static_cast<double>(n) / kDensity));
  system.species.add({"W", 1.0, 0.5});
  system.seed = 42;
  system.step = 1000;
  system.dt = 0.04;
  const Vec3 l = system.box.lengths();
  CounterRng rng(7, StreamId::random_insertion, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 x{rng.uniform() * l.x, rng.uniform() * l.y, rng.uniform() * l.z};
    system.particles.add(x, {}, 1.0, 0.5, 0, static_cast<std::int64_t>(k + 1));
  }
  assign_maxwell_boltzmann(system.particles, kKT, 3, 3);
  spatial_sort(system.particles, system.box, kCutoff + kSkin);
  return system;
}

// Ghosts (width r_c + skin) and a half list built through the force evaluator, as Simulation
// builds them; the benchmarks below time its compute() (forces zeroed, the pair loops, ghost
// forces folded back) or the pieces.
ForceEvaluator make_half_evaluator(System& system) {
  ForceEvaluator forces(NeighborList(kSkin, NeighborStorage::half));
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  forces.rebuild(system);
  return forces;
}

std::size_t pairs_in_range(const System& system, const NeighborList& list) {
  std::size_t n = 0;
  const auto& x = system.particles.x;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (const std::uint32_t j : list.neighbors(i)) n += norm2(x[i] - x[j]) < kCutoff * kCutoff;
  return n;
}

void set_counters(benchmark::State& state, const System& system, const NeighborList& list) {
  const auto n = static_cast<double>(system.particles.n_local());
  const auto in_range = static_cast<double>(pairs_in_range(system, list));
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["s_per_pair_in_range"] = benchmark::Counter(
      in_range, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["pairs_in_range_per_particle"] = in_range / n;
  state.counters["list_entries_per_particle"] = static_cast<double>(list.n_pairs()) / n;
  state.counters["N"] = n;
}

DpdThermostat make_thermostat() {
  return DpdThermostat(PairTable<DpdThermostatParams>(1, {kGamma, kKT, kCutoff, 1.0}));
}

// The full DPD thermostat loop (F^D + F^R), forces only, as on most steps; ghost forces folded
// back as Simulation does.
void BM_DpdThermostat(benchmark::State& state, bool with_random) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_half_evaluator(system);
  const NeighborList& list = forces.list();
  DpdThermostat dpd = make_thermostat();
  for (auto _ : state) {
    if (with_random) {
      forces.compute(system, {}, dpd);
    } else {
      system.particles.zero_forces();
      ForceTally tally;
      dpd.compute_without_random_for_benchmark(system, list, {}, tally);
      forces.fold_forces(system.particles);
    }
    benchmark::DoNotOptimize(system.particles.f.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK_CAPTURE(BM_DpdThermostat, with_random, true)
    ->Arg(24'000)
    ->Arg(192'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DpdThermostat, without_random, false)
    ->Arg(24'000)
    ->Arg(192'000)
    ->Unit(benchmark::kMillisecond);

// The same loop with the virial (a barostat step or a pressure sample).
void BM_DpdThermostatWithVirial(benchmark::State& state) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_half_evaluator(system);
  const NeighborList& list = forces.list();
  DpdThermostat dpd = make_thermostat();
  for (auto _ : state) {
    ForceTally tally = forces.compute(system, {false, true}, dpd);
    benchmark::DoNotOptimize(tally.virial);
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK(BM_DpdThermostatWithVirial)->Arg(24'000)->Unit(benchmark::kMillisecond);

// theta alone: one Philox4x64-10 block and the uniform conversion per in-range pair (the
// pairs' tags, in list order), to compare with the difference of the two loops above.
void BM_DpdPairRandomOnly(benchmark::State& state) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_half_evaluator(system);
  const NeighborList& list = forces.list();
  const ParticleData& p = system.particles;
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (const std::uint32_t j : list.neighbors(i))
      if (norm2(p.x[i] - p.x[j]) < kCutoff * kCutoff) pairs.emplace_back(p.tag[i], p.tag[j]);
  for (auto _ : state) {
    double sum = 0;
    for (const auto& [a, b] : pairs) sum += DpdThermostat::pair_random(42, 1000, a, b);
    benchmark::DoNotOptimize(sum);
  }
  set_counters(state, system, list);
}
BENCHMARK(BM_DpdPairRandomOnly)->Arg(24'000)->Unit(benchmark::kMillisecond);

// The Groot-Warren conservative force through PairInteraction (pair style "dpd" runs this
// loop and the thermostat's).
void BM_DpdConservative(benchmark::State& state) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_half_evaluator(system);
  const NeighborList& list = forces.list();
  PairInteraction<DpdConservative> pair(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(kRepulsion, kCutoff)));
  for (auto _ : state) {
    forces.compute(system, {}, pair);
    benchmark::DoNotOptimize(system.particles.f.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK(BM_DpdConservative)->Arg(24'000)->Arg(192'000)->Unit(benchmark::kMillisecond);

// Pair style "dpd" as a whole (F^C + F^D + F^R): two passes (PairInteraction
// <DpdConservative>, then DpdThermostat) against one fused pass (DpdThermostatParams::a).
void BM_DpdAllTerms(benchmark::State& state, bool fused) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces = make_half_evaluator(system);
  const NeighborList& list = forces.list();
  PairInteraction<DpdConservative> conservative(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(kRepulsion, kCutoff)));
  DpdThermostat thermostat = make_thermostat();
  DpdThermostatParams with_a{kGamma, kKT, kCutoff, 1.0};
  with_a.a = kRepulsion;
  DpdThermostat fused_dpd(PairTable<DpdThermostatParams>(1, with_a));
  Interaction* const two_pass[] = {&conservative, &thermostat};
  for (auto _ : state) {
    if (fused)
      forces.compute(system, {}, fused_dpd);
    else
      forces.compute(system, {}, two_pass);
    benchmark::DoNotOptimize(system.particles.f.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK_CAPTURE(BM_DpdAllTerms, two_pass, false)
    ->Arg(24'000)
    ->Arg(192'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DpdAllTerms, fused, true)
    ->Arg(24'000)
    ->Arg(192'000)
    ->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// Ghosts + half-list build at the DPD water state with the benchmark skin 0.5 (r_c + skin =
// 1.5, ~21 list entries per particle): with beads at |v| ~ 4-5 and dt = 0.04 the list is
// rebuilt every ~2 steps, so this build, not the pair loop, dominates a DPD run.
void BM_DpdListBuild(benchmark::State& state) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces(NeighborList(0.5, NeighborStorage::half));
  forces.list().set_species_cutoffs(PairTable<double>(1, kCutoff));
  const NeighborList& list = forces.list();
  for (auto _ : state) {
    forces.rebuild(system);  // sort_every = 0: Comm::build (it drops the old ghosts), list build
    benchmark::DoNotOptimize(list.flat().data());
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK(BM_DpdListBuild)->Arg(24'000)->Arg(192'000)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The list build alone (ghosts built once), for grid cells of range / m (m = range(1)).
void BM_DpdListOnly(benchmark::State& state) {
  System system = make_dpd_fluid(static_cast<std::size_t>(state.range(0)));
  ForceEvaluator forces(NeighborList(0.5, NeighborStorage::half));
  NeighborList& list = forces.list();
  list.set_species_cutoffs(PairTable<double>(1, kCutoff));
  list.set_cell_subdivision(static_cast<int>(state.range(1)));
  forces.rebuild(system);
  for (auto _ : state) {
    list.build(system.particles, system.box);
    benchmark::DoNotOptimize(list.flat().data());
    benchmark::ClobberMemory();
  }
  set_counters(state, system, list);
}
BENCHMARK(BM_DpdListOnly)
    ->Args({24'000, 1})
    ->Args({24'000, 2})
    ->Args({24'000, 3})
    ->Unit(benchmark::kMillisecond);

}  // namespace
