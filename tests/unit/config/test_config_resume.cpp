// Resuming from a checkpoint (mesopart issue 13): the input rebuilds the structure (species
// with their frozen flag and prescribed motion survive a resume), a checkpoint of another input
// is refused naming what differs, and the run-control keys (run length, dt, [output]) may
// change and are reported.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "config_test_util.hpp"
#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;
using namespace mesopart::config_test;

namespace {

// Grains falling onto a frozen base that slides along x from t = 0.005 (after the
// checkpoint at step 10, t = 0.01, it is already moving), under gravity along -z.
const std::string kGranular = R"([system]
seed = 3
[box]
lo = [0.0, 0.0, -0.5]
hi = [5.0, 5.0, 10.0]
periodic = [true, true, false]
[[species]]
name = "grain"
radius = 0.5
mass = 1.0
[[species]]
name = "base"
radius = 0.5
mass = 1.0
frozen = true
move_velocity = [0.5, 0.0, 0.0]
move_start = 0.005
[[substrate]]
species = "base"
z = 0.0
[particles]
source = "random"
species = "grain"
count = 20
region_lo = [0.0, 0.0, 1.0]
region_hi = [5.0, 5.0, 9.5]
[gravity]
g = [0.0, 0.0, -1.0]
[granular]
normal = "hertz"
[[granular.material]]
species = ["grain", "base"]
young = 1.0e5
poisson = 0.3
restitution = 0.5
mu_s = 0.5
[integrator]
style = "nve_sphere"
dt = 0.001
[run]
steps = 20
[output.thermo]
every = 5
)";

// A small soft-sphere fluid with an RDF analysis.
const std::string kFluid = R"([system]
seed = 11
[[species]]
name = "A"
mass = 1.0
[particles]
source = "lattice"
lattice = "fcc"
count = 108
number_density = 0.8
temperature = 1.0
[[pair]]
style = "lj"
epsilon = 1.0
sigma = 1.0
cutoff = 2.5
[integrator]
style = "nve"
dt = 0.004
[run]
steps = 40
[output.thermo]
every = 10
[analysis.rdf]
every = 5
r_max = 1.5
bins = 20
)";

RunConfig build_in(const std::string& text, const std::string& dir, bool resume) {
  BuildOptions options;
  options.output_directory = dir;
  options.resume = resume;
  return build_from_toml_string(text, "in.toml", options);
}

/// The state of `text` after `steps` steps, as a checkpoint payload (its outputs in dir/a,
/// where a resume must find them).
std::vector<unsigned char> checkpoint_after(const std::string& text, std::uint64_t steps,
                                            const std::string& dir) {
  RunConfig a = build_in(text, dir + "/a", false);
  a.simulation->run(steps);
  return a.simulation->save_state();
}

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST(ConfigResume, FrozenSpeciesStayFrozenAndKeepTheirPrescribedMotion) {
  const std::string dir = scratch_dir();
  const std::vector<unsigned char> state = checkpoint_after(kGranular, 10, dir);
  RunConfig b = build_in(kGranular, dir + "/a", true);
  b.simulation->load_state(state);
  const Species& base = b.simulation->system().species[1];
  EXPECT_TRUE(base.frozen);
  EXPECT_EQ(base.move_velocity, (Vec3{0.5, 0.0, 0.0}));
  EXPECT_EQ(base.move_start, 0.005);
  b.simulation->run(10, false);

  RunConfig straight = build_in(kGranular, dir + "/c", false);
  straight.simulation->run(20);
  const ParticleData& p = straight.simulation->system().particles;
  const ParticleData& q = b.simulation->system().particles;
  ASSERT_EQ(p.n_local(), q.n_local());
  std::size_t frozen = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    SCOPED_TRACE(p.tag[i]);
    ASSERT_EQ(p.tag[i], q.tag[i]);
    EXPECT_TRUE(same_bits(p.x[i], q.x[i]));
    EXPECT_TRUE(same_bits(p.v[i], q.v[i]));
    EXPECT_TRUE(same_bits(p.omega[i], q.omega[i]));
    if (p.species[i] == 1) {
      ++frozen;
      // The base slides at its prescribed velocity and does not fall.
      EXPECT_EQ(q.v[i], (Vec3{0.5, 0.0, 0.0}));
    }
  }
  EXPECT_GT(frozen, 0u);
}

TEST(ConfigResume, AnotherParticleCountIsRefusedNamingBothCounts) {
  const std::string dir = scratch_dir();
  const std::vector<unsigned char> state = checkpoint_after(kFluid, 10, dir);
  RunConfig b = build_in(replace_first(kFluid, "count = 108", "count = 256"), dir + "/a", true);
  const Error e = caught([&] { b.simulation->load_state(state); });
  EXPECT_EQ(e.where(), "checkpoint");
  EXPECT_NE(e.message().find("the checkpoint was written by another input"), std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("particles: 108 in the checkpoint, 256 in the input"),
            std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("particles.count: 108 in the checkpoint, 256 in the input"),
            std::string::npos)
      << e.message();
  // Refused before anything was loaded: the input's own start is intact.
  EXPECT_EQ(b.simulation->system().step, 0u);
  EXPECT_EQ(b.simulation->system().particles.n_local(), 256u);
}

TEST(ConfigResume, ASpeciesPropertyOrParameterThatDiffersIsRefused) {
  const std::string dir = scratch_dir();
  const std::vector<unsigned char> state = checkpoint_after(kFluid, 10, dir);
  {
    RunConfig b = build_in(replace_first(kFluid, "mass = 1.0", "mass = 2.0"), dir + "/a", true);
    const Error e = caught([&] { b.simulation->load_state(state); });
    EXPECT_NE(e.message().find("species 'A' mass: 1 in the checkpoint, 2 in the input"),
              std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("species[0].mass: 1 in the checkpoint, 2 in the input"),
              std::string::npos)
        << e.message();
  }
  {
    RunConfig b = build_in(replace_first(kFluid, "epsilon = 1.0", "epsilon = 1.5"), dir + "/c",
                           true);
    const Error e = caught([&] { b.simulation->load_state(state); });
    EXPECT_NE(e.message().find("1 structural difference:\n    pair[0].epsilon: 1 in the "
                               "checkpoint, 1.5 in the input"),
              std::string::npos)
        << e.message();
  }
  {
    // The seed keys the random numbers of the run: another seed is another run.
    RunConfig b = build_in(replace_first(kFluid, "seed = 11", "seed = 12"), dir + "/d", true);
    const Error e = caught([&] { b.simulation->load_state(state); });
    EXPECT_NE(e.message().find("system.seed: 11 in the checkpoint, 12 in the input"),
              std::string::npos)
        << e.message();
  }
  {
    // An analysis holds sums over the run: dropping it is refused too.
    const std::string no_rdf =
        replace_first(kFluid, "[analysis.rdf]\nevery = 5\nr_max = 1.5\nbins = 20\n", "");
    RunConfig b = build_in(no_rdf, dir + "/e", true);
    const Error e = caught([&] { b.simulation->load_state(state); });
    EXPECT_NE(e.message().find("analysis.rdf.every: 5 in the checkpoint, not given in the input"),
              std::string::npos)
        << e.message();
  }
}

TEST(ConfigResume, RunControlMayChangeAndIsReported) {
  const std::string dir = scratch_dir();
  const std::vector<unsigned char> state = checkpoint_after(kFluid, 10, dir);
  std::string text = replace_first(kFluid, "dt = 0.004", "dt = 0.002");
  text = replace_first(text, "steps = 40", "steps = 80");
  text = replace_first(text, "[output.thermo]\nevery = 10", "[output.thermo]\nevery = 20");
  text += "[output.trajectory]\nevery = 10\n";
  RunConfig b = build_in(text, dir + "/a", true);
  ASSERT_NO_THROW(b.simulation->load_state(state));
  EXPECT_EQ(b.simulation->system().dt, 0.002);
  EXPECT_EQ(b.simulation->system().step, 10u);
  const std::vector<std::string> expected = {
      "output.thermo.every = 20 from the input (checkpoint had 10)",
      "run.steps = 80 from the input (checkpoint had 40)",
      "output.trajectory.every = 10 from the input (checkpoint had none)",
      "dt = 0.002 from the input (checkpoint had 0.004)"};
  EXPECT_EQ(b.simulation->resume_notes(), expected);
  b.simulation->run(5, false);
  EXPECT_EQ(b.simulation->system().step, 15u);

  // The same input reports nothing.
  RunConfig c = build_in(kFluid, dir + "/a", true);
  c.simulation->load_state(state);
  EXPECT_TRUE(c.simulation->resume_notes().empty());
  EXPECT_EQ(c.simulation->system().dt, 0.004);
}

TEST(ConfigResume, EventDrivenCheckpointOfAnotherInputIsRefused) {
  const std::string text = R"([system]
seed = 3
[event_driven]
shape = "sphere"
count = 64
packing_fraction = 0.2
time = 0.4
sample_every = 0.1
[event_driven.checkpoint]
file = "state.ckpt"
)";
  const std::string dir = scratch_dir();
  {
    EventDrivenConfig a =
        build_event_driven_from_toml_string(text, "in.toml", BuildOptions{false, dir + "/a"});
    a.simulation->run(a.schedule);
  }
  const std::string ckpt = dir + "/a/state.ckpt";
  {
    EventDrivenConfig b = build_event_driven_from_toml_string(
        replace_first(text, "count = 64", "count = 108"), "in.toml", BuildOptions{true, dir + "/b"});
    const Error e = caught([&] { b.simulation->load_checkpoint(ckpt); });
    EXPECT_EQ(e.where(), ckpt);
    EXPECT_NE(e.message().find("particles: 64 in the checkpoint, 108 in the input"),
              std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("event_driven.count: 64 in the checkpoint, 108 in the input"),
              std::string::npos)
        << e.message();
  }
  {
    // A longer run is run control: accepted and reported.
    EventDrivenConfig c = build_event_driven_from_toml_string(
        replace_first(text, "time = 0.4", "time = 0.8"), "in.toml", BuildOptions{true, dir + "/a"});
    ASSERT_NO_THROW(c.simulation->load_checkpoint(ckpt));
    EXPECT_EQ(c.simulation->resume_notes(),
              std::vector<std::string>{"event_driven.time = 0.8 from the input (checkpoint had "
                                       "0.4)"});
    EXPECT_EQ(*c.simulation->resumed_sample(), 4u);
  }
}

TEST(ConfigResume, AWriterWithStateMustStayAndStatelessOnesMayComeAndGo) {
  const std::string dir = scratch_dir();
  const std::vector<unsigned char> state = checkpoint_after(kGranular, 10, dir);
  {
    // The substrate writer keeps the reference gap of its strain column: it holds state.
    RunConfig b = build_in(kGranular + "[output.substrates]\nevery = 5\n", dir + "/a", true);
    const Error e = caught([&] { b.simulation->load_state(state); });
    EXPECT_EQ(e.message(),
              "the checkpoint holds the state of the outputs/analyses none, the input makes "
              "'substrates'");
  }
  {
    // Thermo dropped, contacts added: both stateless.
    const std::string text =
        replace_first(kGranular, "[output.thermo]\nevery = 5\n", "[output.contacts]\nevery = 5\n");
    RunConfig c = build_in(text, dir + "/a", true);
    ASSERT_NO_THROW(c.simulation->load_state(state));
    EXPECT_EQ(c.simulation->resume_notes(),
              (std::vector<std::string>{
                  "output.thermo.every not in the input (checkpoint had 5)",
                  "output.contacts.every = 5 from the input (checkpoint had none)"}));
  }
}
