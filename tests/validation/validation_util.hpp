// Helpers shared by the validation tests: building a soft-sphere fluid or an ideal gas as a
// Simulation through the public C++ API (the pattern of tests/unit/simulation), and block
// averages, which give honest standard errors for the correlated time series of an MD run.
// DPD: a Groot-Warren fluid (conservative + thermostat pair terms) and a recorder of T and p.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>

#include <string>
#include <vector>

#include "mesopart/integrators/barostat.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/shardlow.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/observer.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart::validation {

/// n unit-mass particles on an fcc lattice filling a periodic cube at `density`, Maxwell-
/// Boltzmann velocities at kT (centre-of-mass motion removed).
inline System fluid(std::size_t n, double density, double kT, std::uint64_t seed) {
  System s;
  const double length = std::cbrt(static_cast<double>(n) / density);
  s.box = Box({0, 0, 0}, {length, length, length});
  s.species.add({"A", 1.0, 0.5});
  s.seed = seed;
  const auto sites = lattice_for_count(LatticeType::fcc, n, s.box);
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(sites[i], {}, 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  assign_maxwell_boltzmann(s.particles, kT, seed, s.constrained_dof);
  return s;
}

/// n unit-mass points placed uniformly at random in a periodic cube of side `length` (random
/// insertion with a negligible radius, so no exclusion between them), velocities at kT.
inline System ideal_gas(std::size_t n, double length, double kT, std::uint64_t seed) {
  System s;
  s.box = Box::cube(length);
  s.species.add({"A", 1.0, 1e-9});
  s.seed = seed;
  insert_random(s, n, RadiusDistribution::mono(1e-9), 0, ParticleMass::fixed(1.0), seed);
  assign_maxwell_boltzmann(s.particles, kT, seed, s.constrained_dof);
  return s;
}

/// A Simulation of `s` with velocity Verlet and no interaction at all (an ideal gas). The
/// list has nothing to find; a wide skin only makes its rebuilds (which wrap positions into
/// the box) rarer.
inline std::unique_ptr<Simulation> make_free_sim(System s, double dt, double skin = 1.0) {
  s.dt = dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->set_integrator(std::make_unique<VelocityVerlet>());
  sim->neighbor_list().set_skin(skin);
  return sim;
}

/// A Simulation of `s` with U = (1/r)^n (eps = sigma = 1) cut and shifted at rc, and
/// velocity Verlet.
inline std::unique_ptr<Simulation> make_sim(System s, double dt, double n, double rc,
                                            double skin = 0.3) {
  s.dt = dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_interaction(std::make_unique<PairInteraction<InversePower>>(
      PairTable<InversePower::Params>(1, InversePower::make(1.0, 1.0, n, rc))));
  sim->set_integrator(std::make_unique<VelocityVerlet>());
  sim->neighbor_list().set_skin(skin);
  return sim;
}

/// One-species Groot-Warren DPD fluid: F^C = a (1 - r/r_c), and the DPD thermostat (gamma, kT,
/// w_R = 1 - r/r_c) as a separate Interaction, which is returned so Shardlow can take it over.
/// The caller sets the integrator. r_c = 1.
struct DpdFluid {
  std::unique_ptr<Simulation> sim;
  DpdThermostat* thermostat = nullptr;
};

inline DpdFluid make_dpd_sim(System s, double dt, double a, double gamma, double kT,
                             double skin = 0.5) {
  s.dt = dt;
  DpdFluid out;
  out.sim = std::make_unique<Simulation>(std::move(s));
  out.sim->add_interaction(std::make_unique<PairInteraction<DpdConservative>>(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(a, 1.0))));
  auto thermostat = std::make_unique<DpdThermostat>(
      PairTable<DpdThermostatParams>(1, DpdThermostatParams{gamma, kT, 1.0, 1.0}));
  out.thermostat = thermostat.get();
  out.sim->add_interaction(std::move(thermostat));
  out.sim->neighbor_list().set_skin(skin);
  return out;
}

/// Records the kinetic temperature, the pressure (kinetic + virial of every Interaction, so for
/// DPD the conservative, dissipative and random virial) and the number density on its
/// schedule, from the step's own force evaluation.
class ThermoRecorder final : public Observer {
 public:
  explicit ThermoRecorder(std::uint64_t every) : Observer(every) {}
  std::string name() const override { return "thermo_recorder"; }
  bool needs_virial() const override { return true; }
  void observe(const Simulation& sim) override {
    const ThermoSample t = sim.thermo();
    temperature.push_back(t.temperature);
    pressure.push_back(t.pressure);
    density.push_back(t.number_density);
  }
  std::vector<double> temperature, pressure, density;
};

/// Adds a ThermoRecorder to `sim` and returns a reference to it (the Simulation owns it).
inline const ThermoRecorder& record_thermo(Simulation& sim, std::uint64_t every) {
  auto recorder = std::make_unique<ThermoRecorder>(every);
  const ThermoRecorder& ref = *recorder;
  sim.add_observer(std::move(recorder));
  return ref;
}

/// How a DPD run integrates: Groot-Warren velocity Verlet with lambda, or Shardlow's S1
/// splitting; optionally inside a Berendsen barostat.
struct DpdRunSpec {
  enum Scheme { groot_warren, shardlow } scheme = groot_warren;
  double lambda = 0.65;
  double dt = 0.04;
  double a = 25.0, gamma = 4.5, kT = 1.0;
  double skin = 0.5;
  double equilibrate_time = 5.0;  ///< untimed, unrecorded
  double sample_time = 50.0;      ///< recorded every step
  const BarostatParams* barostat = nullptr;
};

/// Series of T, p and rho of every step of the sampling stretch of a DPD run of `s`.
struct DpdSeries {
  std::vector<double> temperature, pressure, density;
};

inline DpdSeries run_dpd(System s, const DpdRunSpec& spec) {
  DpdFluid f = make_dpd_sim(std::move(s), spec.dt, spec.a, spec.gamma, spec.kT, spec.skin);
  std::unique_ptr<Integrator> integrator;
  if (spec.scheme == DpdRunSpec::shardlow)
    integrator = std::make_unique<ShardlowS1>(*f.thermostat);
  else
    integrator = std::make_unique<GrootWarrenVerlet>(spec.lambda);
  if (spec.barostat)
    integrator = std::make_unique<BerendsenBarostat>(std::move(integrator), *spec.barostat);
  f.sim->set_integrator(std::move(integrator));
  f.sim->run(static_cast<std::uint64_t>(std::lround(spec.equilibrate_time / spec.dt)));
  const ThermoRecorder& recorder = record_thermo(*f.sim, 1);
  f.sim->run(static_cast<std::uint64_t>(std::lround(spec.sample_time / spec.dt)), false);
  return {recorder.temperature, recorder.pressure, recorder.density};
}

/// Mean of a time series and its standard error from `n_blocks` contiguous block means
/// (std of the block means / sqrt(n_blocks)). Valid when a block is much longer than the
/// correlation time (check by comparing the error for a few block counts).
struct BlockAverage {
  double mean = 0.0;
  double standard_error = 0.0;
  int n_blocks = 0;
};

inline BlockAverage block_average(std::span<const double> series, int n_blocks) {
  BlockAverage out;
  out.n_blocks = n_blocks;
  const std::size_t per_block = series.size() / static_cast<std::size_t>(n_blocks);
  if (per_block == 0 || n_blocks < 2) return out;
  double sum = 0.0, sum2 = 0.0;
  for (int b = 0; b < n_blocks; ++b) {
    double block = 0.0;
    for (std::size_t k = 0; k < per_block; ++k) block += series[b * per_block + k];
    block /= static_cast<double>(per_block);
    sum += block;
    sum2 += block * block;
  }
  out.mean = sum / n_blocks;
  const double variance = (sum2 - n_blocks * out.mean * out.mean) / (n_blocks - 1);
  out.standard_error = std::sqrt(std::max(variance, 0.0) / n_blocks);
  return out;
}

}  // namespace mesopart::validation
