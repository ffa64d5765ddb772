// The network analysis of a fibre configuration: contacts (cell list, images) and clusters
// (union-find with wrapping), for 10^3 - 10^6 soft-core isotropic spherocylinders of L/D = 10
// near their percolation threshold, the size of one realisation in a threshold study. Uniform
// positions and axes from a plain generator here (the library's generators are not needed to
// time the analysis). Single-core figures: OMP_NUM_THREADS=1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "mesopart/core/random.hpp"
#include "mesopart/fibres/fibre_clusters.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"

using namespace mesopart;

namespace {

constexpr double kAspect = 10.0;  // L / D, D = 1
// Reduced density eta = N v_fibre / V near the wrapping threshold of these fibres at delta = 0
// (the wrapping probability along x of a cube of 10^4 - 10^5 fibres is ~1/2 here; see
// docs/fibres.md).
constexpr double kEta = 0.077;

FibreSet soft_core_fibres(std::size_t n, double eta, std::uint64_t seed) {
  const double d = 1.0, l = kAspect * d;
  const double v = std::numbers::pi * d * d * (l - d) / 4.0 + std::numbers::pi * d * d * d / 6.0;
  FibreSet f;
  f.box = Box::cube(std::cbrt(static_cast<double>(n) * v / eta));
  const double side = f.box.length(0);
  for (std::size_t k = 0; k < n; ++k) {
    CounterRng rng(seed, StreamId::fibre_generation, 0, k);
    const Vec3 c{side * rng.uniform(), side * rng.uniform(), side * rng.uniform()};
    const double z = 2.0 * rng.uniform() - 1.0, phi = 2.0 * std::numbers::pi * rng.uniform();
    const double s = std::sqrt(1.0 - z * z);
    f.add(c, {s * std::cos(phi), s * std::sin(phi), z}, l, d);
  }
  return f;
}

void per_fibre_counters(benchmark::State& state, std::size_t n) {
  state.counters["s_per_fibre"] = benchmark::Counter(
      static_cast<double>(n),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Contacts + clusters + summary: what one configuration of a percolation study costs.
void BM_FibreNetwork(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const FibreSet f = soft_core_fibres(n, kEta, 1);
  FibreNetworkSummary s;
  for (auto _ : state) {
    s = analyse_fibre_network(f, 0.0).summary;
    benchmark::DoNotOptimize(s);
  }
  per_fibre_counters(state, n);
  state.counters["contacts_per_fibre"] = s.contacts_per_fibre;
  state.counters["largest_fraction"] = s.largest_fraction;
  state.counters["wraps_x"] = s.wraps[0] ? 1 : 0;
}
BENCHMARK(BM_FibreNetwork)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

void BM_FibreContacts(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const FibreSet f = soft_core_fibres(n, kEta, 1);
  for (auto _ : state) benchmark::DoNotOptimize(find_fibre_contacts(f, 0.0));
  per_fibre_counters(state, n);
}
BENCHMARK(BM_FibreContacts)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

void BM_FibreClusters(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const FibreSet f = soft_core_fibres(n, kEta, 1);
  const auto contacts = find_fibre_contacts(f, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(find_fibre_clusters(f, contacts, 0.0));
  per_fibre_counters(state, n);
}
BENCHMARK(BM_FibreClusters)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

}  // namespace
