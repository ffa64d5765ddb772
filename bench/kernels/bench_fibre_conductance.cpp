// The network conductance solve (fibres/fibre_conductance) for 10^3 .. 10^6 fibres, by each
// solver. The network is a random simple cubic lattice of side s (s^3 spherical "fibres" at
// unit spacing), each nearest-neighbour bond kept with probability p = 0.5 (well above the
// bond-percolation threshold 0.2488) with a gap uniform in [0, 0.3) and the tunnelling law
// (xi = 0.1: bond conductances over a factor e^3), electrodes on the two x faces, periodic
// along y and z. Timed: the whole call (clusters, pruning, assembly, solve, currents).
// Run: OMP_NUM_THREADS=1 build/bin/bench_kernels --benchmark_filter=FibreConductance
#include <benchmark/benchmark.h>

#include <map>
#include <utility>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/fibres/fibre_conductance.hpp"

using namespace mesopart;

namespace {

constexpr double kKeep = 0.5;

struct Network {
  FibreSet fibres;
  std::vector<FibreContact> contacts;
};

const Network& lattice_network(int side) {
  static std::map<int, Network> cache;
  auto [it, fresh] = cache.try_emplace(side);
  Network& net = it->second;
  if (!fresh) return net;
  const double l = side;
  net.fibres.box = Box({0, 0, 0}, {l, l, l}, {false, true, true});
  auto id = [&](int a, int b, int c) { return std::uint32_t(a + side * (b + side * c)); };
  for (int c = 0; c < side; ++c)
    for (int b = 0; b < side; ++b)
      for (int a = 0; a < side; ++a)
        net.fibres.add({a + 0.5, b + 0.5, c + 0.5}, {1, 0, 0}, 0.5, 0.5);
  CounterRng rng(2026, StreamId::fibre_generation, static_cast<std::uint64_t>(side));
  for (int c = 0; c < side; ++c)
    for (int b = 0; b < side; ++b)
      for (int a = 0; a < side; ++a)
        for (int d = 0; d < 3; ++d) {
          const double keep = rng.uniform(), gap = 0.3 * rng.uniform();
          if (keep >= kKeep) continue;
          int q[3] = {a, b, c};
          if (d == 0 && a == side - 1) continue;  // x is bounded: electrodes there
          Image shift{0, 0, 0};
          if (++q[d] == side) {
            q[d] = 0;
            shift[d] = -1;
          }
          std::uint32_t i = id(a, b, c), j = id(q[0], q[1], q[2]);
          if (shift[d] != 0) std::swap(i, j);  // i < j, j's image one period back
          net.contacts.push_back({i, j, shift, gap});
        }
  return net;
}

void BM_FibreConductance(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const Network& net = lattice_network(side);
  ConductanceOptions o;
  o.electrode_delta = 0.3;
  o.solver =
      state.range(1) == 0 ? ConductanceSolver::cholesky : ConductanceSolver::conjugate_gradient;
  o.preconditioner =
      state.range(1) == 2 ? CgPreconditioner::jacobi : CgPreconditioner::incomplete_cholesky;
  o.cg_tolerance = 1e-10;
  const ResistorModel model{ResistorModel::Law::tunnelling, 1.0, 0.1};
  ConductanceResult r;
  for (auto _ : state) {
    try {
      r = fibre_conductance(net.fibres, net.contacts, 0, model, o);
    } catch (const Error& e) {
      state.SkipWithError(e.what());
      return;
    }
    benchmark::DoNotOptimize(r.conductance);
  }
  state.counters["fibres"] = static_cast<double>(net.fibres.size());
  state.counters["unknowns"] = static_cast<double>(r.unknowns);
  state.counters["iterations"] = static_cast<double>(r.iterations);
  state.counters["G"] = r.conductance;
  state.counters["backbone"] = r.backbone_fraction;
  state.counters["residual"] = r.relative_residual;
  state.counters["mem_MiB"] = r.memory_estimate_bytes / (1024.0 * 1024.0);
  state.SetLabel(o.solver == ConductanceSolver::cholesky        ? "cholesky"
                 : o.preconditioner == CgPreconditioner::jacobi ? "cg+jacobi"
                                                                : "cg+ichol");
}

// side 10, 22, 46, 100: 10^3, 1.06e4, 9.7e4, 10^6 fibres; solver 0 Cholesky, 1 CG + incomplete
// Cholesky, 2 CG + Jacobi. Cholesky at 10^6 is left out: its factorisation ran for minutes
// without finishing (docs/fibres.md "Conductance: speed").
BENCHMARK(BM_FibreConductance)
    ->ArgsProduct({{10, 22, 46}, {0, 1, 2}})
    ->Args({100, 1})
    ->Args({100, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
