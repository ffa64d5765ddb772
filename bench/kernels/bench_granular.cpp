// Granular contact benchmarks on a dense bed: spheres of radius 0.5 on an fcc lattice whose
// nearest-neighbour distance (0.995) is just below the diameter, jittered so that each sphere
// touches ~6-12 of its 12 neighbours, with small random velocities and spins; ~11,000 and
// ~98,000 spheres, half list, skin 0.05, Morton sorted as Simulation does. GranularPair::compute
// (hertz + mindlin, friction 0.5) with and without energy and virial, the contact list build
// (ghosts + list, what a rebuild costs) and the history remap by tag pair that follows a
// rebuild. Single-core figures: OMP_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "mesopart/core/random.hpp"
#include "mesopart/interactions/granular/contact_history.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/spatial_sort.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

constexpr double kRadius = 0.5;
constexpr double kNearest = 0.995;  // fcc nearest-neighbour distance: overlap 0.005
constexpr double kJitter = 0.005;   // +- per component
constexpr double kSkin = 0.05;

System make_bed(int cells) {
  System system;
  const double a = kNearest * std::numbers::sqrt2;
  system.box = Box::cube(cells * a);
  system.species.add({"grain", 1.0, kRadius});
  system.dt = 1e-4;
  const double mass = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;  // rho = 1
  CounterRng rng(11, StreamId::lattice_jitter, 0);
  auto centred = [&] {
    return Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  };
  std::int64_t tag = 0;
  for (const Vec3& site : lattice_positions(LatticeType::fcc, {cells, cells, cells}, a,
                                            Vec3{0.25 * a, 0.25 * a, 0.25 * a})) {
    const std::size_t k = system.particles.add(site + centred() * (2 * kJitter), centred() * 0.02,
                                               mass, kRadius, 0, tag++);
    system.particles.omega[k] = centred() * 0.04;
  }
  spatial_sort(system.particles, system.box, 2 * kRadius + kSkin);
  return system;
}

NeighborList make_list() {
  NeighborList list(kSkin, NeighborStorage::half);
  list.set_species_cutoffs(PairTable<double>(1, 0.0));
  list.set_radius_factor(1.0);
  return list;
}

GranularPair make_pair() {
  ContactSettings s;
  s.normal = NormalModel::hertz;
  s.tangential = TangentialModel::mindlin;
  GranularMaterial m;
  m.young = 1e6;
  m.poisson = 0.3;
  m.restitution = 0.8;
  m.mu_s = 0.5;
  m.mu_k = 0.5;
  return GranularPair(s, {m}, {false});
}

// The bed with its ghosts and contact list, built through the force evaluator as Simulation
// builds them.
struct Bed {
  System system;
  ForceEvaluator forces{make_list()};
  explicit Bed(int cells) : system(make_bed(cells)) { forces.rebuild(system); }
  NeighborList& list() { return forces.list(); }
  const NeighborList& list() const { return forces.list(); }
};

void set_counters(benchmark::State& state, const Bed& bed) {
  const ParticleData& p = bed.system.particles;
  const auto n = static_cast<double>(p.n_local());
  std::size_t touching = 0;
  for (std::size_t i = 0; i < bed.list().rows(); ++i)
    for (const std::uint32_t j : bed.list().neighbors(i))
      touching +=
          norm2(p.x[i] - p.x[j]) < (p.radius[i] + p.radius[j]) * (p.radius[i] + p.radius[j]);
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts_per_particle"] = 2.0 * static_cast<double>(touching) / n;
  state.counters["list_entries_per_particle"] = static_cast<double>(bed.list().n_pairs()) / n;
  state.counters["N"] = n;
}

// Forces and torques, ghosts folded back, as on most steps (flags: energy and virial).
void BM_GranularCompute(benchmark::State& state, bool tally_too) {
  Bed bed(static_cast<int>(state.range(0)));
  GranularPair pair = make_pair();
  const ForceFlags flags{tally_too, tally_too};
  for (auto _ : state) {
    ForceTally tally = bed.forces.compute(bed.system, flags, pair);
    benchmark::DoNotOptimize(bed.system.particles.f.data());
    benchmark::DoNotOptimize(tally);
    benchmark::ClobberMemory();
  }
  set_counters(state, bed);
}
BENCHMARK_CAPTURE(BM_GranularCompute, forces, false)
    ->Arg(14)  // 10,976 spheres
    ->Arg(29)  // 97,556 spheres
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GranularCompute, with_energy_virial, true)
    ->Arg(14)
    ->Unit(benchmark::kMillisecond);

// A rebuild: ghosts and the contact list (r_i + r_j + skin).
void BM_GranularListBuild(benchmark::State& state) {
  Bed bed(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    bed.forces.rebuild(bed.system);  // sort_every = 0: Comm::build, then the list build
    benchmark::DoNotOptimize(bed.list().flat().data());
  }
  set_counters(state, bed);
}
BENCHMARK(BM_GranularListBuild)->Arg(14)->Arg(29)->Unit(benchmark::kMillisecond);

// The history remap after a rebuild (every contact carrying a spring): old entries into the
// tag-pair table, every new entry looked up.
void BM_GranularHistoryRemap(benchmark::State& state) {
  Bed bed(static_cast<int>(state.range(0)));
  GranularPair pair = make_pair();
  ForceTally tally;
  pair.compute(bed.system, bed.list(), {}, tally);  // fills the history of every contact
  ContactHistory history = pair.history();
  for (auto _ : state) {
    bed.list().set_builds(bed.list().builds() + 1);  // looks like a rebuild to sync()
    history.sync(bed.system.particles, bed.list());
    benchmark::DoNotOptimize(history.data());
  }
  state.counters["active_contacts"] = static_cast<double>(history.n_active());
  set_counters(state, bed);
}
BENCHMARK(BM_GranularHistoryRemap)->Arg(14)->Arg(29)->Unit(benchmark::kMillisecond);

}  // namespace
