// Berendsen barostat: an ideal gas relaxes to V = (sum m v^2 / 3) / P0 = N kT / P0 from
// either side; the scaling leaves velocities bit for bit and matches mu from the pressure
// tensor (kinetic + virial); anisotropic coupling moves only the chosen axes; a collapsing
// box and a runaway step stop with clear Errors; bad parameters are refused; NPT DPD
// resumes bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "mesopart/core/error.hpp"
#include "mesopart/integrators/barostat.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;

namespace {

System gas(std::size_t n, double length, std::uint64_t seed) {
  System s;
  s.box = Box::cube(length);
  s.species.add({"A", 1.0, 0.5});
  s.seed = seed;
  const auto sites = lattice_for_count(LatticeType::fcc, n, s.box);
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(sites[i], {}, 1.0 + 0.5 * static_cast<double>(i % 3), 0.5, 0,
                    static_cast<std::int64_t>(i));
  assign_maxwell_boltzmann(s.particles, 1.0, seed, s.constrained_dof);
  return s;
}

/// An inner integrator that does nothing: what the barostat alone does is then visible.
class Frozen final : public Integrator {
 public:
  std::string name() const override { return "frozen"; }
  void initial_integrate(System&) override {}
  void final_integrate(System&, const ForceTally&) override {}
};

BarostatParams params(double p0, double tau, double beta = 1.0) {
  BarostatParams b;
  b.target_pressure = p0;
  b.tau = tau;
  b.compressibility = beta;
  return b;
}

TEST(BerendsenBarostat, IdealGasRelaxesToKineticVolumeFromBothSides) {
  const std::size_t n = 500;
  const double p0 = 1.0;
  for (const double v0_over_v : {0.5, 2.0}) {
    SCOPED_TRACE(v0_over_v);
    System s = gas(n, std::cbrt(v0_over_v * n / p0), 31);
    s.dt = 0.005;
    const std::vector<Vec3> v_start(s.particles.v.begin(), s.particles.v.end());
    Simulation sim(std::move(s));
    sim.set_integrator(
        std::make_unique<BerendsenBarostat>(std::make_unique<VelocityVerlet>(), params(p0, 0.2)));
    sim.run(1000);  // 25 tau
    const ParticleData& p = sim.system().particles;
    // No forces and a barostat that never touches velocities: v is the starting one.
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      const auto k = static_cast<std::size_t>(p.tag[i]);
      ASSERT_EQ(p.v[i], v_start[k]) << "tag " << k;
    }
    const double kinetic_pv = kinetic_tensor(p).trace() / 3.0;  // = P V of the ideal gas
    EXPECT_NEAR(sim.system().box.volume(), kinetic_pv / p0, 1e-6 * kinetic_pv / p0);
    EXPECT_NEAR(sim.system().box.volume(), n * 1.0 / p0, 0.03 * n / p0);
    EXPECT_NEAR(sim.thermo().pressure, p0, 1e-6);
  }
}

TEST(BerendsenBarostat, ScalesBoxAndPositionsByMuAndNeverVelocities) {
  System s = gas(108, 5.0, 32);
  s.dt = 0.01;
  s.box = Box({-1, 2, 0}, {4, 7, 5});  // centre (1.5, 4.5, 2.5), not the origin
  const ParticleData before = s.particles;
  BerendsenBarostat barostat(std::make_unique<Frozen>(), params(2.0, 0.5, 0.3));
  ForceTally tally;
  tally.virial(0, 0) = 40.0;
  tally.virial(1, 1) = 55.0;
  tally.virial(2, 2) = 70.0;
  tally.virial(0, 1) = 9.0;
  const double p_scalar = (kinetic_tensor(s.particles).trace() + 165.0) / 3.0 / 125.0;
  const double mu = std::cbrt(1.0 - 0.3 * 0.01 / 0.5 * (2.0 - p_scalar));
  barostat.final_integrate(s, tally);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(s.box.length(d), 5.0 * mu, 1e-14);
  EXPECT_NEAR(s.box.lo().x + s.box.hi().x, 3.0, 1e-14);
  ASSERT_NE(mu, 1.0);
  for (std::size_t i = 0; i < before.n_local(); ++i) {
    ASSERT_EQ(s.particles.v[i], before.v[i]);  // bit for bit
    const Vec3 centre{1.5, 4.5, 2.5};
    const Vec3 expected = centre + (before.x[i] - centre) * mu;
    EXPECT_NEAR(norm(s.particles.x[i] - expected), 0.0, 1e-13);
  }
}

TEST(BerendsenBarostat, AnisotropicChangesOnlyTheChosenAxes) {
  System s = gas(108, 5.0, 33);
  s.dt = 0.01;
  const ParticleData before = s.particles;
  const Box box_before = s.box;
  BarostatParams b = params(1.0, 0.5, 0.2);
  b.coupling = BarostatParams::anisotropic;
  b.axes = {false, false, true};
  BerendsenBarostat barostat(std::make_unique<Frozen>(), b);
  ForceTally tally;
  tally.virial(0, 0) = 500.0;  // x is far from the target, but not coupled
  tally.virial(2, 2) = 100.0;
  const double p_zz = (kinetic_tensor(s.particles)(2, 2) + 100.0) / 125.0;
  const double mu_z = 1.0 - 0.2 * 0.01 / 0.5 * (1.0 - p_zz);
  barostat.final_integrate(s, tally);
  EXPECT_EQ(s.box.length(0), box_before.length(0));
  EXPECT_EQ(s.box.length(1), box_before.length(1));
  EXPECT_NEAR(s.box.length(2), 5.0 * mu_z, 1e-14);
  ASSERT_GT(std::abs(mu_z - 1.0), 1e-4);
  for (std::size_t i = 0; i < before.n_local(); ++i) {
    ASSERT_EQ(s.particles.v[i], before.v[i]);
    ASSERT_EQ(s.particles.x[i].x, before.x[i].x);
    ASSERT_EQ(s.particles.x[i].y, before.x[i].y);
    EXPECT_NEAR(s.particles.x[i].z, 2.5 + (before.x[i].z - 2.5) * mu_z, 1e-14);
  }
}

std::unique_ptr<Simulation> dpd_npt(System s, double dt, const BarostatParams& b) {
  s.dt = dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_interaction(std::make_unique<PairInteraction<DpdConservative>>(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(25.0, 1.0))));
  sim->add_interaction(std::make_unique<DpdThermostat>(
      PairTable<DpdThermostatParams>(1, DpdThermostatParams{4.5, 1.0, 1.0, 1.0})));
  sim->set_integrator(
      std::make_unique<BerendsenBarostat>(std::make_unique<GrootWarrenVerlet>(0.65), b));
  // One step moves a fast DPD bead ~0.2 at dt = 0.04; the run stops if a bead moves more
  // than the skin between builds (rebuilt after skin/2), so 0.3 is too tight here.
  sim->neighbor_list().set_skin(0.5);
  return sim;
}

System dpd_fluid(double length, std::uint64_t seed) {
  System s =
      gas(static_cast<std::size_t>(std::lround(3.0 * length * length * length)), length, seed);
  for (std::size_t i = 0; i < s.particles.n_local(); ++i) s.particles.mass[i] = 1.0;
  assign_maxwell_boltzmann(s.particles, 1.0, seed, s.constrained_dof);
  return s;
}

TEST(BerendsenBarostat, CollapsingBoxStopsWithAClearError) {
  // P0 = 100 is far above what rho = 3 gives (about 24): the box shrinks ~2.6% a step
  // until a length would drop below twice the cut-off.
  auto sim = dpd_npt(dpd_fluid(2.4, 34), 0.01, params(100.0, 0.01, 0.001));
  try {
    sim->run(100);
    FAIL() << "expected the box to collapse";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("collapsing"), std::string::npos) << what;
    EXPECT_NE(what.find("twice the largest cut-off"), std::string::npos) << what;
    EXPECT_NE(e.hint().find("tau"), std::string::npos);
    EXPECT_NE(e.where().find("step"), std::string::npos);
  }
  EXPECT_GE(sim->system().box.length(0), 2.0);
}

TEST(BerendsenBarostat, RunawayStepStopsWithAClearError) {
  auto sim = dpd_npt(dpd_fluid(3.0, 35), 0.01, params(1e4, 0.01, 0.1));
  try {
    sim->run(5);
    FAIL() << "expected a runaway-step error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("in one step"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("reachable pressure"), std::string::npos);
  }
  EXPECT_EQ(sim->system().box.length(0), 3.0);  // nothing was scaled
}

TEST(BerendsenBarostat, BadParametersAreRefused) {
  auto make = [](BarostatParams b, bool with_inner = true) {
    return BerendsenBarostat(with_inner ? std::make_unique<Frozen>() : nullptr, b);
  };
  EXPECT_THROW(make(params(1, 0.0)), Error);
  EXPECT_THROW(make(params(1, -1.0)), Error);
  EXPECT_THROW(make(params(1, 1.0, 0.0)), Error);
  EXPECT_THROW(make(params(1, 1.0, -2.0)), Error);
  EXPECT_THROW(make(params(std::nan(""), 1.0)), Error);
  EXPECT_THROW(make(params(1, 1.0), false), Error);
  BarostatParams partial = params(1, 1);
  partial.axes = {true, false, true};
  EXPECT_THROW(make(partial), Error);  // isotropic needs all axes
  partial.coupling = BarostatParams::anisotropic;
  EXPECT_NO_THROW(make(partial));
  partial.axes = {false, false, false};
  EXPECT_THROW(make(partial), Error);
}

TEST(BerendsenBarostat, NameNeedsAndBoundedAxis) {
  BerendsenBarostat barostat(std::make_unique<VelocityVerlet>(), params(1, 1));
  EXPECT_EQ(barostat.name(), "nve+barostat");
  EXPECT_TRUE(barostat.needs().virial);
  System s = gas(32, 4.0, 36);
  s.box = Box({0, 0, 0}, {4, 4, 4}, {true, true, false});
  EXPECT_THROW(barostat.final_integrate(s, ForceTally{}), Error);
}

// Through Simulation::setup's resumed path, which must rebuild ghosts and list in the box of
// the last build (a barostat has changed it since; in the current box a saved reference
// position can lie outside and be wrapped).
TEST(BerendsenBarostat, NptDpdResumesBitForBit) {
  const BarostatParams b = params(23.6, 0.5, 0.01);
  auto straight = dpd_npt(dpd_fluid(5.0, 37), 0.04, b);
  straight->run(200);
  auto first = dpd_npt(dpd_fluid(5.0, 37), 0.04, b);
  first->run(100);
  auto second = dpd_npt(dpd_fluid(4.0, 90), 0.04, b);
  second->load_state(first->save_state());
  second->run(100, false);
  EXPECT_EQ(straight->system().box.lengths(), second->system().box.lengths());
  EXPECT_NE(straight->system().box.length(0), 5.0);  // the barostat did act
  const ParticleData& x = straight->system().particles;
  const ParticleData& y = second->system().particles;
  ASSERT_EQ(x.n_local(), y.n_local());
  for (std::size_t i = 0; i < x.n_local(); ++i) {
    ASSERT_EQ(x.x[i], y.x[i]);
    ASSERT_EQ(x.v[i], y.v[i]);
  }
}

}  // namespace
