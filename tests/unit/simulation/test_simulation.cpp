// The step loop on a small soft-sphere fluid: forces vs the numerical gradient of the total
// energy, Newton's third law (zero net force), momentum conservation, NVE energy error ~ dt^2,
// identical trajectories for 1 and 2 threads, and the explosion guards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mesopart/core/error.hpp"
#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/kernels/lennard_jones.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/observers/writers.hpp"
#include "mesopart/simulation/simulation.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

System fluid(std::size_t n, double density, double kT, std::uint64_t seed,
             std::array<bool, 3> periodic = {true, true, true}) {
  System s;
  const double length = std::cbrt(static_cast<double>(n) / density);
  s.box = Box({0, 0, 0}, {length, length, length}, periodic);
  s.species.add({"A", 1.0, 0.5});
  s.seed = seed;
  const auto sites = lattice_for_count(LatticeType::fcc, n, s.box);
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(sites[i], {}, 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  assign_maxwell_boltzmann(s.particles, kT, seed, s.constrained_dof);
  return s;
}

std::unique_ptr<Simulation> make_sim(System s, double dt, int n = 50, double rc = 1.5) {
  s.dt = dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_interaction(std::make_unique<PairInteraction<InversePower>>(
      PairTable<InversePower::Params>(1, InversePower::make(1.0, 1.0, n, rc))));
  sim->set_integrator(std::make_unique<VelocityVerlet>());
  sim->neighbor_list().set_skin(0.3);
  return sim;
}

TEST(Simulation, ForcesAreMinusGradientOfTotalEnergy) {
  System s = fluid(256, 0.7, 1.0, 3);
  // Disorder the lattice a little so forces are not zero by symmetry.
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    s.particles.x[i] += Vec3{0.03 * std::sin(i * 1.7), 0.03 * std::cos(i * 2.3),
                             0.03 * std::sin(i * 0.9)};
  auto sim = make_sim(std::move(s), 0.001, 12, 2.0);
  sim->setup();
  sim->compute_forces({true, true});
  ParticleData& p = sim->system().particles;
  const std::vector<Vec3> f(p.f.begin(), p.f.begin() + static_cast<long>(p.n_local()));
  for (std::size_t i : {0ul, 17ul, 100ul, 255ul})
    for (int d = 0; d < 3; ++d) {
      const double h = 1e-6;
      const double x0 = p.x[i][d];
      p.x[i][d] = x0 + h;
      const double ep = sim->compute_forces({true, false}).energy;
      p.x[i][d] = x0 - h;
      const double em = sim->compute_forces({true, false}).energy;
      p.x[i][d] = x0;
      EXPECT_NEAR(f[i][d], -(ep - em) / (2 * h), 1e-5 * std::max(1.0, std::abs(f[i][d])));
    }
}

TEST(Simulation, NewtonsThirdLawAndVirialSymmetry) {
  System s = fluid(500, 0.76, 1.0, 4);
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    s.particles.x[i] += Vec3{0.05 * std::sin(i * 1.3), 0.05 * std::cos(i * 0.7), 0.0};
  auto sim = make_sim(std::move(s), 0.001);
  sim->setup();
  const ForceTally t = sim->compute_forces({true, true});
  Vec3 net{};
  double fmax = 0;
  for (std::size_t i = 0; i < sim->system().particles.n_local(); ++i) {
    net += sim->system().particles.f[i];
    fmax = std::max(fmax, norm(sim->system().particles.f[i]));
  }
  EXPECT_LT(norm(net), 1e-10 * fmax * 500);
  EXPECT_NEAR(t.virial(0, 1), t.virial(1, 0), 1e-9 * std::abs(t.virial.trace()));
}

TEST(Simulation, MomentumConservedAndEnergyErrorScalesAsDtSquared) {
  double fluctuation[2] = {0, 0};
  const double dts[2] = {0.002, 0.001};
  for (int k = 0; k < 2; ++k) {
    auto sim = make_sim(fluid(500, 0.6, 1.0, 5), dts[k]);
    sim->setup();
    const Vec3 p0 = total_momentum(sim->system().particles);
    double e_min = HUGE_VAL, e_max = -HUGE_VAL;
    const int steps = static_cast<int>(0.6 / dts[k]);
    for (int s = 0; s < steps; ++s) {
      sim->run(1, false);
      const double e =
          sim->compute_forces({true, false}).energy + kinetic_energy(sim->system().particles);
      e_min = std::min(e_min, e);
      e_max = std::max(e_max, e);
    }
    fluctuation[k] = e_max - e_min;
    const Vec3 p1 = total_momentum(sim->system().particles);
    EXPECT_LT(norm(p1 - p0), 1e-11);
  }
  // Halving dt divides the energy error by about 4.
  const double ratio = fluctuation[0] / fluctuation[1];
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.5);
}

#ifdef MESOPART_HAVE_OPENMP
TEST(Simulation, IdenticalTrajectoryForOneAndTwoThreads) {
  std::vector<Vec3> x[2];
  std::vector<double> energy(2);
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    auto sim = make_sim(fluid(9000, 0.76, 1.0, 6), 0.001);  // > kSumBlock: several blocks
    sim->run(100);
    energy[t] = sim->compute_forces({true, true}).energy;
    x[t] = sim->system().particles.x;
  }
  omp_set_num_threads(2);
  ASSERT_EQ(x[0].size(), x[1].size());
  for (std::size_t i = 0; i < x[0].size(); ++i) ASSERT_EQ(x[0][i], x[1][i]) << i;
  EXPECT_EQ(energy[0], energy[1]);
}
#endif

TEST(Simulation, BerendsenReachesTarget) {
  auto s = fluid(500, 0.5, 2.0, 7);
  s.dt = 0.002;
  auto sim = make_sim(std::move(s), 0.002);
  sim->set_integrator(std::make_unique<Berendsen>(1.0, 0.05));
  sim->run(1000);
  EXPECT_NEAR(temperature(sim->system().particles, 3), 1.0, 0.03);
}

TEST(Simulation, OverlapStopsWithPairNamed) {
  auto s = fluid(108, 0.5, 0.0, 8);
  s.particles.x[5] = s.particles.x[9] + Vec3{0.3, 0, 0};
  auto sim = make_sim(std::move(s), 0.005);
  try {
    sim->setup();
    FAIL() << "expected an overlap error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tag 5"), std::string::npos) << what;
    EXPECT_NE(what.find("tag 9"), std::string::npos) << what;
    EXPECT_NE(e.hint().find("minimize"), std::string::npos);
  }
}

TEST(Simulation, NanStopsWithStepAndParticleAndCallsFailureHandler) {
  auto sim = make_sim(fluid(108, 0.5, 1.0, 9), 0.001);
  sim->setup();
  sim->system().particles.v[3] = {std::nan(""), 0, 0};
  bool handler_called = false;
  sim->set_failure_handler([&](const Simulation&) { handler_called = true; });
  try {
    sim->run(10);
    FAIL() << "expected a NaN error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
  }
  EXPECT_TRUE(handler_called);
}

TEST(Simulation, BoxShorterThanTwiceCutoffIsRefused) {
  auto sim = make_sim(fluid(32, 10.0, 1.0, 10), 0.001, 50, 1.5);  // L = 1.47
  EXPECT_THROW(sim->setup(), Error);
}

TEST(Simulation, ParticleOutsideBoundedBoxIsRefused) {
  auto s = fluid(108, 0.5, 1.0, 11, {true, true, false});
  s.particles.x[2].z = s.box.hi().z + 0.1;
  auto sim = make_sim(std::move(s), 0.001);
  EXPECT_THROW(sim->setup(), Error);
}

TEST(Simulation, ResumeFromStateIsBitForBit) {
  auto straight = make_sim(fluid(2000, 0.7, 1.0, 12), 0.002);
  straight->run(300);
  auto first = make_sim(fluid(2000, 0.7, 1.0, 12), 0.002);
  first->run(150);
  const auto state = first->save_state();
  auto second = make_sim(fluid(10, 0.7, 1.0, 99), 0.002);  // overwritten by the state
  second->load_state(state);
  second->run(150, false);
  const auto& a = straight->system().particles;
  const auto& b = second->system().particles;
  ASSERT_EQ(a.n_local(), b.n_local());
  for (std::size_t i = 0; i < a.n_local(); ++i) {
    ASSERT_EQ(a.tag[i], b.tag[i]);
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.v[i], b.v[i]);
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mesopart_sim_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(Simulation, StopCheckEndsTheRunAfterThatStep) {
  auto sim = make_sim(fluid(108, 0.5, 1.0, 13), 0.002);
  int polls = 0;
  sim->set_stop_check([&] { return ++polls == 7; });
  EXPECT_EQ(sim->run(20), 7u);
  EXPECT_EQ(sim->system().step, 7u);
  EXPECT_EQ(polls, 7);
  // Asked on the last step, the run is complete: the check is not even polled then.
  sim->set_stop_check([] { return true; });
  EXPECT_EQ(sim->run(1), 1u);
}

// The frames written after the checkpoint by a run that then died are cut away on resume,
// not written twice; what is before the checkpoint stays as it was.
TEST(Simulation, ResumeCutsOutputsBackToTheCheckpoint) {
  const std::string dir = scratch("resume_cut");
  const std::string straight_path = dir + "/straight.xyz", split_path = dir + "/split.xyz";
  auto straight = make_sim(fluid(108, 0.5, 1.0, 14), 0.002);
  straight->add_observer(std::make_unique<ExtxyzWriter>(straight_path, 5, false));
  straight->run(40);
  auto first = make_sim(fluid(108, 0.5, 1.0, 14), 0.002);
  first->add_observer(std::make_unique<ExtxyzWriter>(split_path, 5, false));
  first->run(20);
  const std::vector<unsigned char> state = first->save_state();
  first->run(12, false);  // frames of steps 25, 30: written, then the run "dies"
  first.reset();
  auto resumed = make_sim(fluid(10, 0.5, 1.0, 99), 0.002);
  resumed->add_observer(std::make_unique<ExtxyzWriter>(split_path, 5, true));
  resumed->load_state(state);
  resumed->run(20, false);
  const std::string a = slurp(straight_path), b = slurp(split_path);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(dir);
}

}  // namespace
