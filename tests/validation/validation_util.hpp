// Helpers shared by the validation tests: building a soft-sphere fluid or an ideal gas as a
// Simulation through the public C++ API (the pattern of tests/unit/simulation), and block
// averages, which give honest standard errors for the correlated time series of an MD run.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>

#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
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
