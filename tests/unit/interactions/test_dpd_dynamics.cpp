// A small DPD fluid (rho = 3, a = 25, gamma = 4.5, kT = 1, r_c = 1) run with velocity Verlet +
// DpdConservative + DpdThermostat: total momentum conserved to round-off over 10^4 steps,
// the same seed gives the same trajectory and another seed another, 1 and 2 OpenMP threads
// give the same bits, and the fluctuation-dissipation check: the mean kinetic temperature
// at small dt sits at the thermostat's kT.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/simulation.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

constexpr double kDensity = 3.0;
constexpr double kRepulsion = 25.0;
constexpr double kGamma = 4.5;
constexpr double kKT = 1.0;
constexpr double kCutoff = 1.0;
// At dt = 0.04 a fast bead (|v| ~ 4, common among hundreds at kT = 1) moves 0.16 in one step,
// enough to pass from under skin/2 to over the skin between two list checks with skin 0.3,
// which Simulation stops on. 0.5 keeps the 10^4-step runs clear of that guard.
constexpr double kSkinAtLargeDt = 0.5;

// n particles on an fcc lattice at rho = 3 with Maxwell-Boltzmann velocities at kT (drawn
// with velocity_seed); `seed` keys the DPD random force.
std::unique_ptr<Simulation> dpd_fluid(std::size_t n, double dt, std::uint64_t seed,
                                      std::uint64_t velocity_seed = 11, double skin = 0.3) {
  System s;
  s.box = Box::cube(std::cbrt(static_cast<double>(n) / kDensity));
  s.species.add({"W", 1.0, 0.5});
  s.seed = seed;
  s.dt = dt;
  const auto sites = lattice_for_count(LatticeType::fcc, n, s.box);
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(sites[i], {}, 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  assign_maxwell_boltzmann(s.particles, kKT, velocity_seed, s.constrained_dof);
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_interaction(std::make_unique<PairInteraction<DpdConservative>>(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(kRepulsion, kCutoff))));
  sim->add_interaction(std::make_unique<DpdThermostat>(
      PairTable<DpdThermostatParams>(1, {kGamma, kKT, kCutoff, 1.0})));
  sim->set_integrator(std::make_unique<VelocityVerlet>());
  sim->neighbor_list().set_skin(skin);
  return sim;
}

TEST(DpdDynamics, MomentumConservedToRoundOffOver10000Steps) {
  // 375 particles (box 5), dt = 0.04 (the Groot-Warren step): random kicks sigma/sqrt(dt) =
  // 15 per pair. Every pair force is exactly antisymmetric; folding ghost forces reorders
  // sums, so P drifts only by round-off: measured |P| ~ 1e-12 after 10^4 steps against a
  // momentum scale sum |m v| ~ 600.
  auto sim = dpd_fluid(375, 0.04, 5, 11, kSkinAtLargeDt);
  sim->setup();
  const Vec3 p0 = total_momentum(sim->system().particles);
  EXPECT_LT(norm(p0), 1e-12);
  double largest = 0;
  for (int block = 0; block < 10; ++block) {
    sim->run(1000, false);
    largest = std::max(largest, norm(total_momentum(sim->system().particles) - p0));
  }
  EXPECT_LT(largest, 1e-10);
  // The run really was thermostatted and moving (guards a test that passes on a frozen
  // system).
  const double t = temperature(sim->system().particles, 3);
  EXPECT_GT(t, 0.8);
  EXPECT_LT(t, 1.3);
  RecordProperty("momentum_drift", std::to_string(largest));
  std::printf("DPD momentum drift over 10^4 steps: %.3g\n", largest);
}

std::vector<Vec3> trajectory_end(std::uint64_t seed, std::uint64_t velocity_seed, int steps) {
  auto sim = dpd_fluid(375, 0.04, seed, velocity_seed, kSkinAtLargeDt);
  sim->run(static_cast<std::uint64_t>(steps), false);
  const ParticleData& p = sim->system().particles;
  // By tag: the spatial sort reorders the arrays.
  std::vector<Vec3> x(p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i)
    x[static_cast<std::size_t>(p.tag[i])] = sim->system().box.unwrap(p.x[i], p.image[i]);
  return x;
}

TEST(DpdDynamics, SameSeedSameTrajectoryOtherSeedOtherTrajectory) {
  const auto a = trajectory_end(5, 11, 300);
  const auto b = trajectory_end(5, 11, 300);
  const auto c = trajectory_end(6, 11, 300);  // same start, other random forces
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "tag " << i;
  double rms = 0;
  for (std::size_t i = 0; i < a.size(); ++i) rms += norm2(a[i] - c[i]);
  rms = std::sqrt(rms / static_cast<double>(a.size()));
  // After 300 steps (t = 12) the two noise histories have decorrelated the particles by
  // about a diffusion length, far above round-off.
  EXPECT_GT(rms, 0.1);
}

#ifdef MESOPART_HAVE_OPENMP
TEST(DpdDynamics, IdenticalTrajectoryForOneAndTwoThreads) {
  // 9000 particles: above kParallelMinimum rows, so the phased pair loop really runs on two
  // threads; forces, positions, velocities and the D + R virial must agree bit for bit.
  std::vector<Vec3> x[2], v[2];
  Mat3 virial[2];
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    auto sim = dpd_fluid(9000, 0.04, 8, 11, kSkinAtLargeDt);
    sim->run(30, false);
    virial[t] = sim->compute_forces({true, true}).virial;
    x[t] = sim->system().particles.x;
    v[t] = sim->system().particles.v;
  }
  omp_set_num_threads(2);
  ASSERT_EQ(x[0].size(), x[1].size());
  for (std::size_t i = 0; i < x[0].size(); ++i) {
    ASSERT_EQ(x[0][i], x[1][i]) << i;
    ASSERT_EQ(v[0][i], v[1][i]) << i;
  }
  EXPECT_EQ(virial[0], virial[1]);
}
#endif

TEST(DpdDynamics, MeanTemperatureIsThermostatKTAtSmallDt) {
  // Fluctuation-dissipation: with sigma^2 = 2 gamma kT the kinetic temperature is kT, up to a
  // velocity-Verlet bias that at dt = 0.01 is below 0.5% (Groot & Warren 1997 fig. 3 and
  // the validation runs). 648 particles, 250 steps to forget the start, then 3000
  // steps sampled every step; the standard error comes from 30 blocks of 100 steps (t = 1,
  // several velocity-relaxation times 1/(gamma-rate) ~ 0.1). Expect |<T> - kT| < 4 SE +
  // 0.005; a wrong sigma (e.g. sigma^2 = gamma kT) would give T = 0.5.
  auto sim = dpd_fluid(648, 0.01, 21);
  sim->run(250, false);
  const int n_blocks = 30, block_steps = 100;
  std::vector<double> block_mean(n_blocks, 0.0);
  for (int b = 0; b < n_blocks; ++b) {
    for (int s = 0; s < block_steps; ++s) {
      sim->run(1, false);
      block_mean[b] += temperature(sim->system().particles, 3) / block_steps;
    }
  }
  const double mean = std::accumulate(block_mean.begin(), block_mean.end(), 0.0) / n_blocks;
  double var = 0;
  for (double m : block_mean) var += (m - mean) * (m - mean);
  var /= (n_blocks - 1);
  const double se = std::sqrt(var / n_blocks);
  RecordProperty("mean_kT", std::to_string(mean));
  RecordProperty("standard_error", std::to_string(se));
  std::printf("DPD <kT> = %.5f +- %.5f (target %.1f)\n", mean, se, kKT);
  EXPECT_NEAR(mean, kKT, 4 * se + 0.005);
  EXPECT_LT(se, 0.01);  // the check has teeth: 4 SE + 0.005 stays below 4.5%
}

}  // namespace
