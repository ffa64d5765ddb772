// Event-driven hard spheres: collisions per second of HardSphereMD at packing fraction 0.40
// (unit diameter and mass, kT = 1) for N = 10^3 .. 10^6. Set-up (random insertion at 0.30,
// Lubachevsky-Stillinger growth to 0.40, 2 collisions per sphere to relax) is untimed; each
// iteration processes N collisions, with their cell crossings and queue compactions. With the
// cell grid the cost per collision should grow only slowly with N (log N heap depth, cache).
#include <benchmark/benchmark.h>

#include <cmath>

#include "mesopart/events/hard_sphere_md.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"

using namespace mesopart;

namespace {

HardSphereMD make_fluid(std::size_t n) {
  System s;
  s.box = Box::cube(box_length_for_packing_fraction(n, 0.125, 0.30));
  insert_random(s, n, RadiusDistribution::mono(0.5), 0, ParticleMass::fixed(1.0), 7);
  assign_maxwell_boltzmann(s.particles, 1.0, 7, 3);
  HardSphereMD md(s);
  md.compress({.target_packing_fraction = 0.40, .kT = 1.0, .diameter_growth_rate = 0.2});
  md.run_collisions(n);
  return md;
}

void BM_HardSphereCollisions(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  HardSphereMD md = make_fluid(n);
  const std::uint64_t before = md.total_collisions();
  const std::uint64_t crossings_before = md.cell_crossings();
  const std::uint64_t stale_before = md.stale_events();
  for (auto _ : state) md.run_collisions(n);
  const auto collisions = static_cast<double>(md.total_collisions() - before);
  state.counters["collisions_per_s"] = benchmark::Counter(collisions, benchmark::Counter::kIsRate);
  state.counters["crossings_per_collision"] =
      static_cast<double>(md.cell_crossings() - crossings_before) / collisions;
  state.counters["stale_per_collision"] =
      static_cast<double>(md.stale_events() - stale_before) / collisions;
  state.counters["queue_per_particle"] =
      static_cast<double>(md.queue_size()) / static_cast<double>(n);
}
BENCHMARK(BM_HardSphereCollisions)
    ->Arg(1'000)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
