// The DPD integrators on a small DPD fluid (rho = 3, a = 25, gamma = 4.5, kT = 1, r_c = 1):
// Groot-Warren VV with lambda = 0.5 is velocity Verlet bit for bit; GW VV and Shardlow S1
// conserve momentum to round-off; Shardlow keeps kT at dt = 0.05; both resume bit for bit;
// one Shardlow pair update against its closed form (inside the box and across a face).
#include <gtest/gtest.h>

#include <cmath>

#include "mesopart/core/error.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/shardlow.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/force_evaluator.hpp"
#include "mesopart/simulation/simulation.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

constexpr double kGamma = 4.5;

System dpd_fluid(double length, std::uint64_t seed, double density = 3.0) {
  System s;
  s.box = Box::cube(length);
  s.species.add({"W", 1.0, 0.5});
  s.seed = seed;
  const auto n = static_cast<std::size_t>(std::lround(density * length * length * length));
  const auto sites = lattice_for_count(LatticeType::fcc, n, s.box);
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(sites[i], {}, 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  assign_maxwell_boltzmann(s.particles, 1.0, seed, s.constrained_dof);
  return s;
}

enum class Scheme { velocity_verlet, groot_warren, shardlow };

std::unique_ptr<Simulation> dpd_sim(System s, double dt, Scheme scheme, double lambda = 0.65) {
  s.dt = dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_interaction(std::make_unique<PairInteraction<DpdConservative>>(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(25.0, 1.0))));
  auto thermostat = std::make_unique<DpdThermostat>(
      PairTable<DpdThermostatParams>(1, DpdThermostatParams{kGamma, 1.0, 1.0, 1.0}));
  DpdThermostat& thermostat_ref = *thermostat;
  sim->add_interaction(std::move(thermostat));
  switch (scheme) {
    case Scheme::velocity_verlet:
      sim->set_integrator(std::make_unique<VelocityVerlet>());
      break;
    case Scheme::groot_warren:
      sim->set_integrator(std::make_unique<GrootWarrenVerlet>(lambda));
      break;
    case Scheme::shardlow:
      sim->set_integrator(std::make_unique<ShardlowS1>(thermostat_ref));
      break;
  }
  // One step moves a fast DPD bead ~0.2 at dt = 0.04; the run stops if a bead moves more
  // than the skin between builds (rebuilt after skin/2), so 0.3 is too tight here.
  sim->neighbor_list().set_skin(0.5);
  return sim;
}

void expect_same_trajectory(const Simulation& a_sim, const Simulation& b_sim) {
  const ParticleData& a = a_sim.system().particles;
  const ParticleData& b = b_sim.system().particles;
  ASSERT_EQ(a.n_local(), b.n_local());
  for (std::size_t i = 0; i < a.n_local(); ++i) {
    ASSERT_EQ(a.tag[i], b.tag[i]) << i;
    ASSERT_EQ(a.x[i], b.x[i]) << "tag " << a.tag[i];
    ASSERT_EQ(a.v[i], b.v[i]) << "tag " << a.tag[i];
  }
}

TEST(GrootWarrenVerlet, LambdaHalfIsVelocityVerletBitForBit) {
  auto vv = dpd_sim(dpd_fluid(5.0, 21), 0.04, Scheme::velocity_verlet);
  auto gw = dpd_sim(dpd_fluid(5.0, 21), 0.04, Scheme::groot_warren, 0.5);
  vv->run(300);
  gw->run(300);
  // Enough list builds that the spatial sort (every 20 builds) reordered the particles
  // mid-run: the kept half-kicked velocities must follow their tags.
  EXPECT_GT(gw->neighbor_list().builds(), 40u);
  expect_same_trajectory(*vv, *gw);

  // ... and lambda matters: 0.65 gives another trajectory.
  auto gw65 = dpd_sim(dpd_fluid(5.0, 21), 0.04, Scheme::groot_warren, 0.65);
  gw65->run(300);
  double diff = 0;
  for (std::size_t i = 0; i < gw65->system().particles.n_local(); ++i)
    diff += norm(gw65->system().particles.v[i] - vv->system().particles.v[i]);
  EXPECT_GT(diff, 1.0);
}

TEST(GrootWarrenVerlet, LambdaOutsideZeroOneIsRefused) {
  EXPECT_THROW(GrootWarrenVerlet(-0.1), Error);
  EXPECT_THROW(GrootWarrenVerlet(1.5), Error);
  EXPECT_THROW(GrootWarrenVerlet(std::nan("")), Error);
  EXPECT_EQ(GrootWarrenVerlet(0.65).name(), "dpd_vv");
}

void expect_momentum_conserved(Scheme scheme) {
  auto sim = dpd_sim(dpd_fluid(5.0, 22), 0.04, scheme);
  sim->setup();
  const Vec3 p0 = total_momentum(sim->system().particles);
  double worst = 0;
  for (int block = 0; block < 20; ++block) {
    sim->run(100, false);
    worst = std::max(worst, norm(total_momentum(sim->system().particles) - p0));
  }
  // 375 particles with |m v| ~ 1: round-off is ~1e-14 per step, a random walk over 2000
  // steps; a missing or one-sided kick would be of order 1.
  EXPECT_LT(worst, 1e-11);
  // The thermostat did act: the state is not the conservative NVE one (kT stays near 1).
  EXPECT_NEAR(temperature(sim->system().particles, 3), 1.0, 0.15);
}

TEST(GrootWarrenVerlet, ConservesMomentumOver2000Steps) {
  expect_momentum_conserved(Scheme::groot_warren);
}

TEST(ShardlowS1, ConservesMomentumOver2000Steps) {
  expect_momentum_conserved(Scheme::shardlow);
}

TEST(ShardlowS1, SwitchesTheThermostatOff) {
  DpdThermostat thermostat(PairTable<DpdThermostatParams>(1, DpdThermostatParams{kGamma}));
  ASSERT_TRUE(thermostat.enabled());
  const ShardlowS1 shardlow(thermostat);
  EXPECT_FALSE(thermostat.enabled());
  EXPECT_EQ(shardlow.name(), "shardlow");
}

double mean_temperature(Simulation& sim, int equilibrate, int samples) {
  sim.run(static_cast<std::uint64_t>(equilibrate));
  double sum = 0;
  for (int k = 0; k < samples; ++k) {
    sim.run(1, false);
    sum += temperature(sim.system().particles, 3);
  }
  return sum / samples;
}

TEST(ShardlowS1, KeepsTemperatureAtLargeTimeStep) {
  // 648 particles: one sample scatters by sqrt(2/(3N)) = 3%, the mean of 1200 correlated
  // samples by about 0.5%. Measured: 1.010 and 1.018 at dt = 0.05 (two random sequences),
  // 1.006 at dt = 0.04, 0.998 at dt = 0.025 — the excess is velocity Verlet's error on the
  // a = 25 repulsion (omega dt ~ 0.5), not the D + R sweep's (see the ideal-gas test below).
  auto sim = dpd_sim(dpd_fluid(6.0, 23), 0.05, Scheme::shardlow);
  sim->neighbor_list().set_skin(0.6);  // 0.25 a step for the fastest beads at dt = 0.05
  EXPECT_NEAR(mean_temperature(*sim, 200, 1200), 1.0, 0.03);
}

TEST(ShardlowS1, DissipativeAndRandomSweepAloneHoldsTemperatureAtLargeTimeStep) {
  // a = 0: no conservative force, so only the pair sweep acts on the velocities; S1 then
  // holds kT to within the statistics even at dt = 0.05 (measured 0.997 and 0.999).
  System s = dpd_fluid(6.0, 26);
  s.dt = 0.05;
  Simulation sim(std::move(s));
  auto thermostat = std::make_unique<DpdThermostat>(
      PairTable<DpdThermostatParams>(1, DpdThermostatParams{kGamma, 1.0, 1.0, 1.0}));
  DpdThermostat& thermostat_ref = *thermostat;
  sim.add_interaction(std::move(thermostat));
  sim.set_integrator(std::make_unique<ShardlowS1>(thermostat_ref));
  sim.neighbor_list().set_skin(0.6);  // free flight: fast beads, and they start hot
  // Start hot: the sweep alone must bring kT down to 1.
  for (Vec3& v : sim.system().particles.v) v *= std::sqrt(2.0);
  EXPECT_NEAR(mean_temperature(sim, 200, 1200), 1.0, 0.012);
}

void expect_resume_bit_for_bit(Scheme scheme) {
  auto straight = dpd_sim(dpd_fluid(5.0, 24), 0.04, scheme);
  straight->run(200);
  auto first = dpd_sim(dpd_fluid(5.0, 24), 0.04, scheme);
  first->run(100);
  const auto state = first->save_state();
  auto second = dpd_sim(dpd_fluid(4.0, 98), 0.04, scheme);  // overwritten by the state
  second->load_state(state);
  second->run(100, false);
  expect_same_trajectory(*straight, *second);
}

TEST(GrootWarrenVerlet, ResumesBitForBit) {
  expect_resume_bit_for_bit(Scheme::groot_warren);
}

TEST(ShardlowS1, ResumesBitForBit) {
  expect_resume_bit_for_bit(Scheme::shardlow);
}

TEST(GrootWarrenVerlet, ResumeWithAnotherLambdaIsRefused) {
  auto first = dpd_sim(dpd_fluid(5.0, 25), 0.04, Scheme::groot_warren, 0.65);
  first->run(5);
  auto second = dpd_sim(dpd_fluid(5.0, 25), 0.04, Scheme::groot_warren, 0.6);
  EXPECT_THROW(second->load_state(first->save_state()), Error);
}

// One pair, masses 1 and 2, r = 0.4 along a tilted axis; a Shardlow sweep against the
// closed form of its two half steps. With M = 1/m_i + 1/m_j, g = gamma w^2 dt/2 and
// s = sigma w theta sqrt(dt)/2: after the explicit half u1 = u0 + M (s - g u0), after the
// implicit one u2 = u1 + M (s - g u2); the velocities change along e only, momentum fixed.
struct OnePair {
  System system;
  ForceEvaluator evaluator;
};

OnePair one_pair(const Vec3& xi, const Vec3& xj, NeighborStorage storage) {
  OnePair c;
  c.evaluator = ForceEvaluator(NeighborList(0.3, storage));
  System& s = c.system;
  s.box = Box::cube(5.0);
  s.species.add({"W", 1.0, 0.5});
  s.seed = 77;
  s.step = 11;
  s.dt = 0.05;
  s.particles.add(xi, {1.0, 1.0, -0.5}, 1.0, 0.5, 0, 40);
  s.particles.add(xj, {-1.0, -1.0, 0.5}, 2.0, 0.5, 0, 3);
  c.evaluator.list().set_species_cutoffs(PairTable<double>(1, 1.0));
  c.evaluator.rebuild(s);  // ghost width 1.0 + 0.3
  return c;
}

void check_one_pair(const Vec3& xi, const Vec3& xj, double kT,
                    NeighborStorage storage = NeighborStorage::half) {
  OnePair c = one_pair(xi, xj, storage);
  DpdThermostat thermostat(
      PairTable<DpdThermostatParams>(1, DpdThermostatParams{kGamma, kT, 1.0, 1.0}));
  ShardlowS1 shardlow(thermostat);
  ParticleData& p = c.system.particles;
  const Vec3 vi0 = p.v[0], vj0 = p.v[1];
  const Vec3 momentum0 = vi0 * 1.0 + vj0 * 2.0;
  shardlow.pair_sweep(c.system, c.evaluator.list());

  const Vec3 d = c.system.box.min_image(xi - xj);
  const double r = norm(d);
  const Vec3 e = d * (1.0 / r);
  const double w = 1.0 - r;
  const double dt = c.system.dt;
  const double g = 0.5 * kGamma * w * w * dt;
  const double theta = DpdThermostat::pair_random(77, 12, 3, 40);  // the step being made
  const double s = 0.5 * std::sqrt(2 * kGamma * kT) * w * theta * std::sqrt(dt);
  const double m_sum = 1.0 / 1.0 + 1.0 / 2.0;
  const double u0 = dot(e, vi0 - vj0);
  const double u1 = u0 + m_sum * (s - g * u0);
  const double u2 = (u1 + m_sum * s) / (1.0 + m_sum * g);
  const Vec3 vi = p.v[0], vj = p.v[1];
  EXPECT_NEAR(dot(e, vi - vj), u2, 1e-14);
  // Only the component along e changes.
  EXPECT_NEAR(norm((vi - vi0) - e * dot(e, vi - vi0)), 0.0, 1e-15);
  EXPECT_NEAR(norm((vj - vj0) - e * dot(e, vj - vj0)), 0.0, 1e-15);
  EXPECT_NEAR(norm(vi * 1.0 + vj * 2.0 - momentum0), 0.0, 1e-15);
  // The friction did remove relative velocity (or the noise added some): u changed.
  EXPECT_GT(std::abs(u2 - u0), 0.05);
}

TEST(ShardlowS1, OnePairMatchesClosedFormWithoutNoise) {
  check_one_pair({2.5, 2.5, 2.5}, {2.5 + 0.2, 2.5 + 0.3, 2.5 - 0.1}, 0.0);
}

TEST(ShardlowS1, OnePairMatchesClosedFormWithNoise) {
  check_one_pair({2.5, 2.5, 2.5}, {2.5 + 0.2, 2.5 + 0.3, 2.5 - 0.1}, 1.0);
}

TEST(ShardlowS1, OnePairAcrossAPeriodicFaceUpdatesBothSources) {
  // The same geometry split by the x face: j is seen through a ghost.
  check_one_pair({0.1, 2.5, 2.5}, {4.9 - 0.1, 2.5 - 0.3, 2.5 + 0.1}, 1.0);
}

TEST(ShardlowS1, FullListVisitsEachPairOnce) {
  // A full list holds the pair in both rows; updating it twice would miss the closed form.
  check_one_pair({2.5, 2.5, 2.5}, {2.5 + 0.2, 2.5 + 0.3, 2.5 - 0.1}, 1.0, NeighborStorage::full);
  check_one_pair({0.1, 2.5, 2.5}, {4.9 - 0.1, 2.5 - 0.3, 2.5 + 0.1}, 1.0, NeighborStorage::full);
}

#ifdef MESOPART_HAVE_OPENMP
TEST(DpdIntegrators, IdenticalTrajectoryForOneAndTwoThreads) {
  // 3 * 10^3 = 3000 particles, above kParallelMinimum: the force loops and the kicks run
  // threaded; Shardlow's sweep is serial by design.
  for (const Scheme scheme : {Scheme::groot_warren, Scheme::shardlow}) {
    std::unique_ptr<Simulation> sims[2];
    for (int t = 0; t < 2; ++t) {
      omp_set_num_threads(t + 1);
      sims[t] = dpd_sim(dpd_fluid(10.0, 27), 0.04, scheme);
      sims[t]->run(40);
    }
    omp_set_num_threads(2);
    expect_same_trajectory(*sims[0], *sims[1]);
  }
}
#endif

}  // namespace
