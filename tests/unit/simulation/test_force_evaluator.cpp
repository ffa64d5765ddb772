// ForceEvaluator, the force-evaluation seam: it goes through its Comm for every ghost build,
// ghost update and fold (a plugged-in Comm sees each call; a full list folds nothing); half and
// full lists give the same forces; the list's cut-offs come from the interactions and a box
// shorter than twice the cut-off is refused; the spatial sort runs on its schedule only; a
// jump beyond what the list covered stops with an error; the resume path rebuilds the list of
// the last build and continues bit for bit; Simulation's forces are its evaluator's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mesopart/comm/serial_comm.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/spatial_sort.hpp"
#include "mesopart/simulation/force_evaluator.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;

namespace {

// A SerialComm that counts the calls the evaluator makes through the Comm interface.
struct CountingComm final : Comm {
  mutable int builds = 0, updates = 0, folds = 0;
  SerialComm serial;
  void build(ParticleData& p, const Box& box, double ghost_width) const override {
    ++builds;
    serial.build(p, box, ghost_width);
  }
  void update_ghosts(ParticleData& p, const Box& box) const override {
    ++updates;
    serial.update_ghosts(p, box);
  }
  void fold_forces(ParticleData& p) const override {
    ++folds;
    serial.fold_forces(p);
  }
};

// A disordered fcc fluid of 256 spheres in a periodic cube (side ~7.1).
System fluid() {
  System s;
  const double length = std::cbrt(256 / 0.7);
  s.box = Box::cube(length);
  s.species.add({"A", 1.0, 0.5});
  const auto sites = lattice_for_count(LatticeType::fcc, 256, s.box);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const Vec3 jitter{0.05 * std::sin(i * 1.7), 0.05 * std::cos(i * 2.3), 0.05 * std::sin(i * 0.9)};
    s.particles.add(sites[i] + jitter, {0.1 * std::cos(i * 0.7), 0.0, 0.0}, 1.0, 0.5, 0,
                    static_cast<std::int64_t>(1000 - i));
  }
  return s;
}

std::unique_ptr<Interaction> soft_spheres(double rc = 1.5) {
  return std::make_unique<PairInteraction<InversePower>>(
      PairTable<InversePower::Params>(1, InversePower::make(1.0, 1.0, 12, rc)));
}

ForceEvaluator evaluator(NeighborStorage storage, std::unique_ptr<Comm> comm) {
  ForceEvaluator e(NeighborList(0.3, storage), std::move(comm));
  e.add_interaction(soft_spheres());
  return e;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(ForceEvaluator, GoesThroughItsCommAndFoldsOnlyForAHalfList) {
  for (const NeighborStorage storage : {NeighborStorage::half, NeighborStorage::full}) {
    auto comm = std::make_unique<CountingComm>();
    const CountingComm& calls = *comm;
    System s = fluid();
    ForceEvaluator e = evaluator(storage, std::move(comm));
    e.configure(s);
    EXPECT_EQ(&e.comm(), &calls);
    const int folds_per_evaluation = storage == NeighborStorage::half ? 1 : 0;
    e.evaluate(s, {});
    EXPECT_EQ(calls.builds, 1);
    EXPECT_EQ(calls.updates, 0);
    EXPECT_EQ(calls.folds, folds_per_evaluation);
    EXPECT_GT(s.particles.n_ghost(), 0u);
    // Unmoved: no rebuild, the ghosts follow their sources.
    EXPECT_FALSE(e.refresh(s));
    e.compute(s, {});
    EXPECT_EQ(calls.builds, 1);
    EXPECT_EQ(calls.updates, 1);
    EXPECT_EQ(calls.folds, 2 * folds_per_evaluation);
    // Moved by more than half the skin: rebuilt.
    s.particles.x[3].x += 0.2;
    EXPECT_TRUE(e.refresh(s));
    EXPECT_EQ(calls.builds, 2);
    EXPECT_EQ(e.list().builds(), 2u);
  }
}

TEST(ForceEvaluator, HalfAndFullListsGiveTheSameForces) {
  System half_system = fluid(), full_system = fluid();
  ForceEvaluator half = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  ForceEvaluator full = evaluator(NeighborStorage::full, std::make_unique<SerialComm>());
  half.configure(half_system);
  full.configure(full_system);
  const ForceTally th = half.evaluate(half_system, {true, true});
  const ForceTally tf = full.evaluate(full_system, {true, true});
  EXPECT_GT(th.energy, 0.0);
  EXPECT_NEAR(th.energy, tf.energy, 1e-12 * th.energy);
  Vec3 net;
  double largest = 0.0;
  for (std::size_t i = 0; i < half_system.particles.n_local(); ++i) {
    const Vec3 fh = half_system.particles.f[i], ff = full_system.particles.f[i];
    largest = std::max(largest, norm(ff));
    EXPECT_LT(norm(fh - ff), 1e-10 * (1.0 + norm(ff))) << "particle " << i;
    net += fh;
  }
  EXPECT_GT(largest, 1.0);
  EXPECT_LT(norm(net), 1e-10 * largest);  // the ghosts' halves were folded back
  for (std::size_t g = 0; g < half_system.particles.n_ghost(); ++g)
    EXPECT_EQ(half_system.particles.f[half_system.particles.n_local() + g], Vec3{});
}

TEST(ForceEvaluator, ConfiguresTheListFromItsInteractionsAndRefusesASmallBox) {
  System s = fluid();
  ForceEvaluator e;
  e.add_interaction(soft_spheres(1.2));
  e.add_interaction(soft_spheres(1.7));
  e.configure(s);
  EXPECT_EQ(e.interactions().size(), 2u);
  EXPECT_DOUBLE_EQ(e.list().max_cutoff(s.particles), 1.7);
  ForceEvaluator wide;
  wide.add_interaction(soft_spheres(4.0));
  try {
    wide.configure(s);
    FAIL() << "a box of side 7.1 with a cut-off of 4 was accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("less than twice the cut-off"), std::string::npos)
        << err.what();
  }
}

TEST(ForceEvaluator, SortsOnItsScheduleOnly) {
  System s = fluid();
  ForceEvaluator e = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  e.configure(s);
  const std::vector<std::int64_t> added = s.particles.tag;
  ForceEvaluator unsorted = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  System u = fluid();
  unsorted.rebuild(u);  // sort_every = 0 by default: the order stays as added
  EXPECT_EQ(std::vector<std::int64_t>(u.particles.tag.begin(), u.particles.tag.begin() + 256),
            added);

  e.set_sort_every(3);
  e.rebuild(s);  // build 0: sorted
  const std::vector<std::int64_t> sorted(s.particles.tag.begin(), s.particles.tag.begin() + 256);
  EXPECT_NE(sorted, added);
  // Builds 1 and 2 keep whatever order the locals have; build 3 sorts again (inside a cell
  // the sort keeps the order it finds, so the reversed order gives its own result).
  auto reverse_locals = [&] {
    std::vector<std::uint32_t> order(256);
    for (std::uint32_t k = 0; k < 256; ++k) order[k] = 255 - k;
    s.particles.clear_ghosts();
    s.particles.permute_local(order);
  };
  for (int build = 1; build <= 3; ++build) {
    reverse_locals();
    const std::vector<std::int64_t> before(s.particles.tag.begin(), s.particles.tag.begin() + 256);
    ParticleData want = s.particles;
    want.permute_local(spatial_sort_order(want, s.box, e.list().ghost_width(want)));
    e.rebuild(s);
    const std::vector<std::int64_t> after(s.particles.tag.begin(), s.particles.tag.begin() + 256);
    if (build < 3) {
      EXPECT_EQ(after, before) << "build " << build;
    } else {
      EXPECT_NE(after, before);
      EXPECT_EQ(after, std::vector<std::int64_t>(want.tag.begin(), want.tag.begin() + 256));
    }
  }
}

TEST(ForceEvaluator, StopsWhenAParticleJumpedFartherThanTheListCovers) {
  System s = fluid();
  s.step = 41;
  ForceEvaluator e = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  e.configure(s);
  e.evaluate(s, {});
  s.particles.x[7].y += 1.2;  // > skin/2 + r_c/2 = 0.9
  try {
    e.evaluate(s, {});
    FAIL() << "a jump of 1.2 went through";
  } catch (const Error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("moved 1.2"), std::string::npos) << what;
    EXPECT_NE(what.find("step 41"), std::string::npos) << what;
  }
  s.particles.x[7].y = std::nan("");
  EXPECT_THROW(e.evaluate(s, {}), Error);
}

TEST(ForceEvaluator, ResumeRebuildsTheListOfTheLastBuildAndContinuesBitForBit) {
  // Drift particles along their velocities, evaluating each step; checkpoint the list state
  // between builds, load it into a fresh evaluator and rebuild at the reference: the
  // continuation gives the same forces, bit for bit, as the uninterrupted one.
  auto drift = [](System& s) {
    for (std::size_t i = 0; i < s.particles.n_local(); ++i) s.particles.x[i] += s.particles.v[i];
  };
  System whole = fluid();
  ForceEvaluator e = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  e.set_sort_every(2);
  e.configure(whole);
  for (int k = 0; k < 4; ++k) {
    drift(whole);
    e.evaluate(whole, {});
  }
  ASSERT_GT(e.list().builds(), 1u);
  ByteWriter w;
  e.save_state(w);
  System resumed = whole;
  resumed.particles.clear_ghosts();
  ForceEvaluator r = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  r.set_sort_every(2);
  r.configure(resumed);
  EXPECT_FALSE(r.has_reference_for(resumed));
  ByteReader in(w.bytes());
  r.load_state(in);
  ASSERT_TRUE(r.has_reference_for(resumed));
  r.rebuild_at_reference(resumed);
  EXPECT_EQ(r.list().builds(), e.list().builds());
  EXPECT_EQ(r.list().flat(), e.list().flat());
  const std::uint64_t builds_before = e.list().builds();
  for (int k = 0; k < 6; ++k) {
    drift(whole);
    drift(resumed);
    e.evaluate(whole, {});
    r.evaluate(resumed, {});
    ASSERT_TRUE(same_bits(whole.particles.x, resumed.particles.x)) << "step " << k;
    ASSERT_TRUE(same_bits(whole.particles.f, resumed.particles.f)) << "step " << k;
  }
  EXPECT_GT(e.list().builds(), builds_before);  // rebuilds (and a sort) after the resume
}

TEST(ForceEvaluator, SimulationEvaluatesThroughIt) {
  // A Simulation's list and interactions are those of its evaluator, and a run's forces equal,
  // bit for bit, those of a ForceEvaluator stepped by hand with the same set-up (sort every 20
  // builds, the Simulation default).
  System start = fluid();
  start.dt = 0.01;
  for (Vec3& v : start.particles.v) v *= 10.0;  // |v| up to 1: a list rebuild every ~15 steps
  Simulation sim(start);
  sim.add_interaction(soft_spheres());
  sim.set_integrator(std::make_unique<VelocityVerlet>());
  sim.neighbor_list().set_skin(0.3);
  EXPECT_EQ(&sim.force_evaluator().list(), &sim.neighbor_list());
  EXPECT_EQ(&sim.force_evaluator().interactions(), &sim.interactions());
  sim.setup();

  System s = start;
  ForceEvaluator e = evaluator(NeighborStorage::half, std::make_unique<SerialComm>());
  e.set_sort_every(20);
  e.configure(s);
  e.rebuild(s);
  ForceFlags flags;
  flags.advance_history = false;
  e.compute(s, flags);
  ASSERT_TRUE(same_bits(sim.system().particles.f, s.particles.f));
  VelocityVerlet vv;
  sim.run(30);
  for (int k = 0; k < 30; ++k) {
    vv.initial_integrate(s);
    ++s.step;
    const ForceTally tally = e.evaluate(s, vv.needs());
    vv.final_integrate(s, tally);
  }
  EXPECT_GT(e.list().builds(), 1u);
  EXPECT_EQ(sim.neighbor_list().builds(), e.list().builds());
  EXPECT_TRUE(same_bits(sim.system().particles.x, s.particles.x));
  EXPECT_TRUE(same_bits(sim.system().particles.f, s.particles.f));
}
