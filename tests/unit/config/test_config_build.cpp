// A good input builds the Simulation it describes: particles, box, species, pair parameters
// (mixing rules checked numerically), integrator, neighbour list and observers; and the
// on-the-fly analyses write their results and resume exactly from a saved state.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "config_test_util.hpp"
#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/kernels/lennard_jones.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/simulation/observers/analysis_observers.hpp"

using namespace mesopart;
using namespace mesopart::config_test;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A Kob-Andersen-like binary LJ mixture on an fcc lattice, Berendsen thermostat.
const std::string kMixture = R"(
[system]
seed = 11

[[species]]
name = "A"
mass = 1.0
radius = 0.5

[[species]]
name = "B"
mass = 2.0
radius = 0.44

[particles]
source = "lattice"
lattice = "fcc"
count = 500
number_density = 1.2
species = ["A", "B"]
composition = [0.8, 0.2]
temperature = 1.5

[[pair]]
style = "lj"
mixing = "arithmetic"
shift = false

[[pair.species_params]]
species = "A"
epsilon = 1.0
sigma = 1.0

[[pair.species_params]]
species = "B"
epsilon = 0.5
sigma = 0.88

[[pair.coeff]]
species = ["B", "A"]
epsilon = 1.5
cutoff = 2.0

[neighbor]
skin = 0.4
sort_every = 5

[integrator]
style = "berendsen"
dt = 0.002
temperature = 0.9
tau = 0.25

[run]
steps = 1000
threads = 2

[output.thermo]
every = 50
file = "th.csv"

[output.checkpoint]
file = "ck_{step}.bin"
every = 500
)";

}  // namespace

TEST(ConfigBuild, MixtureOnALattice) {
  const RunConfig config = build_input(kMixture);
  const Simulation& sim = *config.simulation;
  const System& s = sim.system();

  // Box: a cube holding 500 particles at number density 1.2.
  const double length = std::cbrt(500 / 1.2);
  for (int d = 0; d < 3; ++d) {
    EXPECT_DOUBLE_EQ(s.box.lo()[d], 0.0);
    EXPECT_NEAR(s.box.length(d), length, 1e-12);
    EXPECT_TRUE(s.box.periodic(d));
  }
  // Particles: 400 A and 100 B with their species' mass and radius, inside the box.
  const ParticleData& p = s.particles;
  ASSERT_EQ(p.n_local(), 500u);
  int n_b = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    EXPECT_TRUE(s.box.contains(p.x[i]));
    EXPECT_EQ(p.tag[i], static_cast<std::int64_t>(i));
    n_b += p.species[i] == 1;
    EXPECT_DOUBLE_EQ(p.mass[i], p.species[i] == 1 ? 2.0 : 1.0);
    EXPECT_DOUBLE_EQ(p.radius[i], p.species[i] == 1 ? 0.44 : 0.5);
  }
  EXPECT_EQ(n_b, 100);
  // Velocities at the requested temperature (exactly, after the rescale).
  EXPECT_NEAR(temperature(p, s.constrained_dof), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(config.initial_kT, 1.5);
  EXPECT_EQ(s.seed, 11u);

  // Pair parameters: Lorentz-Berthelot for BB, the explicit coeff for AB.
  ASSERT_EQ(sim.interactions().size(), 1u);
  const auto* lj = dynamic_cast<const PairInteraction<LennardJones>*>(sim.interactions()[0].get());
  ASSERT_NE(lj, nullptr);
  const auto& aa = lj->params()(0, 0);
  const auto& ab = lj->params()(0, 1);
  const auto& bb = lj->params()(1, 1);
  EXPECT_DOUBLE_EQ(aa.epsilon, 1.0);
  EXPECT_DOUBLE_EQ(aa.rcut, 2.5);
  EXPECT_DOUBLE_EQ(aa.shift, 0.0);  // shift = false
  EXPECT_DOUBLE_EQ(bb.epsilon, 0.5);
  EXPECT_DOUBLE_EQ(bb.sigma2, 0.88 * 0.88);
  EXPECT_DOUBLE_EQ(bb.rcut, 2.5 * 0.88);
  // AB: epsilon from the coeff, sigma arithmetic (1 + 0.88) / 2 = 0.94, cutoff from the coeff.
  EXPECT_DOUBLE_EQ(ab.epsilon, 1.5);
  EXPECT_DOUBLE_EQ(ab.sigma2, 0.94 * 0.94);
  EXPECT_DOUBLE_EQ(ab.rcut, 2.0);
  EXPECT_DOUBLE_EQ(lj->params()(1, 0).epsilon, 1.5);

  // Integrator and neighbour list.
  const auto* berendsen = dynamic_cast<const Berendsen*>(config.simulation->integrator());
  ASSERT_NE(berendsen, nullptr);
  EXPECT_DOUBLE_EQ(berendsen->target_kT(), 0.9);
  EXPECT_DOUBLE_EQ(berendsen->tau(), 0.25);
  EXPECT_DOUBLE_EQ(s.dt, 0.002);
  EXPECT_DOUBLE_EQ(sim.neighbor_list().skin(), 0.4);

  // Run settings and outputs.
  EXPECT_EQ(config.steps, 1000u);
  EXPECT_EQ(config.threads, 2);
  EXPECT_EQ(config.progress_every, 10u);
  EXPECT_FALSE(config.minimize.enabled);
  EXPECT_DOUBLE_EQ(config.minimize.fire.dt0, 0.002);  // default: the integrator's dt
  ASSERT_EQ(sim.observers().size(), 2u);
  EXPECT_EQ(sim.observers()[0]->name(), "thermo");
  EXPECT_EQ(sim.observers()[0]->every(), 50u);
  EXPECT_EQ(sim.observers()[1]->name(), "checkpoint");
  EXPECT_TRUE(config.checkpoint.enabled);
  EXPECT_TRUE(config.checkpoint.write_final);
  EXPECT_EQ(config.checkpoint.every, 500u);
  EXPECT_EQ(config.checkpoint.path,
            (fs::path(config.output_directory) / "ck_{step}.bin").lexically_normal().string());
  // Created at the first write (a failed set-up must not truncate an earlier run's file).
  EXPECT_FALSE(fs::exists(fs::path(config.output_directory) / "th.csv"));
  config.simulation->run(1);
  for (const auto& o : config.simulation->observers()) o->finish(*config.simulation);
  EXPECT_TRUE(fs::exists(fs::path(config.output_directory) / "th.csv"));
}

TEST(ConfigBuild, GeometricMixingIsTheDefault) {
  const std::string text = R"(
[[species]]
name = "big"
[[species]]
name = "small"
radius = 0.3
[particles]
source = "lattice"
lattice = "sc"
count = 64
packing_fraction = 0.3
species = ["big", "small"]
composition = [1, 1]
[[pair]]
style = "inverse_power"
n = 24
[[pair.species_params]]
species = "big"
epsilon = 2.0
sigma = 1.0
[[pair.species_params]]
species = "small"
epsilon = 0.5
sigma = 0.6
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 0
)";
  const RunConfig config = build_input(text);
  const auto* ip = dynamic_cast<const PairInteraction<InversePower>*>(
      config.simulation->interactions()[0].get());
  ASSERT_NE(ip, nullptr);
  const auto& ab = ip->params()(0, 1);
  EXPECT_DOUBLE_EQ(ab.epsilon, 1.0);  // sqrt(2 * 0.5)
  EXPECT_DOUBLE_EQ(ab.sigma2, 0.6);   // sqrt(1 * 0.6)^2
  EXPECT_DOUBLE_EQ(ab.n, 24.0);
  EXPECT_NEAR(ab.rcut, std::sqrt(0.6) * std::pow(10.0, 0.25), 1e-12);  // U(r_c) = 1e-6 eps
  EXPECT_NEAR(ab.shift, 1e-6 * 1.0, 1e-18);
  // Packing fraction 0.3 of 32 + 32 spheres of radius 0.5 and 0.3: V = sum v_i / 0.3.
  const double v_spheres = 4.0 / 3.0 * std::numbers::pi * 32 * (0.125 + 0.027);
  EXPECT_NEAR(config.simulation->system().box.volume(), v_spheres / 0.3, 1e-9);
  // No temperature given: the particles start at rest.
  EXPECT_EQ(kinetic_energy(config.simulation->system().particles), 0.0);
  EXPECT_EQ(config.simulation->integrator()->name(), "nve");
}

TEST(ConfigBuild, ExplicitBoxAndWcaFromRegistry) {
  const std::string text = R"(
[box]
lo = [-2, -2, 0]
hi = [2, 2, 5]
periodic = [true, true, false]
[[species]]
name = "A"
[particles]
source = "lattice"
lattice = "bcc"
count = 16
[[pair]]
style = "wca"
epsilon = 1.0
sigma = 1.0
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 10
)";
  const RunConfig config = build_input(text);
  const System& s = config.simulation->system();
  EXPECT_EQ(s.box.lo().x, -2.0);
  EXPECT_EQ(s.box.hi().z, 5.0);
  EXPECT_FALSE(s.box.periodic(2));
  EXPECT_EQ(s.particles.n_local(), 16u);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_TRUE(s.box.contains(s.particles.x[i]));
  const auto* wca = dynamic_cast<const PairInteraction<WeeksChandlerAndersen>*>(
      config.simulation->interactions()[0].get());
  ASSERT_NE(wca, nullptr);
  EXPECT_DOUBLE_EQ(wca->params()(0, 0).rcut, std::pow(2.0, 1.0 / 6.0));
  EXPECT_EQ(config.simulation->interactions()[0]->name(), "wca");
}

TEST(ConfigBuild, RegistryNamesMatchTheInteractions) {
  PairTable<PairCoefficients> one(1, PairCoefficients{});
  for (const PairStyle& style : pair_styles()) EXPECT_EQ(style.make(one)->name(), style.name);
  EXPECT_THROW(pair_style("morse"), Error);
}

TEST(ConfigBuild, ParticlesFromAnExtxyzFileRelativeToTheInput) {
  const std::string dir = scratch_dir();
  System start;
  start.box = Box({0, 0, 0}, {6, 7, 8});
  start.species.add({"A", 1.0, 0.5});
  start.species.add({"B", 3.0, 0.7});
  start.particles.add({1, 1, 1}, {0.1, 0, 0}, 1.0, 0.5, 0, 0);
  start.particles.add({3, 3, 3}, {0, -0.2, 0}, 3.0, 0.7, 1, 1);
  start.particles.add({5, 5, 5}, {0, 0, 0.3}, 1.0, 0.5, 0, 2);
  {
    std::ofstream out(fs::path(dir) / "start.xyz");
    write_extxyz_frame(out, start);
    start.particles.x[0] = {2, 2, 2};
    start.step = 100;
    write_extxyz_frame(out, start);
  }
  const std::string text = R"(
[[species]]
name = "A"
[[species]]
name = "B"
mass = 3.0
[particles]
source = "file"
file = "start.xyz"
frame = -1
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 10
)";
  BuildOptions options;
  options.output_directory = dir;
  const RunConfig config =
      build_from_toml_string(text, (fs::path(dir) / "in.toml").string(), options);
  const System& s = config.simulation->system();
  EXPECT_DOUBLE_EQ(s.box.length(1), 7.0);
  ASSERT_EQ(s.particles.n_local(), 3u);
  EXPECT_EQ(s.particles.x[0], (Vec3{2, 2, 2}));     // the last frame
  EXPECT_EQ(s.particles.v[1], (Vec3{0, -0.2, 0}));  // velocities kept: no temperature given
  EXPECT_EQ(s.particles.species[1], 1);
  EXPECT_EQ(s.step, 0u);  // a new run restarts the clock
  EXPECT_FALSE(config.assigned_velocities);

  // A [box] with only `periodic` keeps the file's box and changes its periodicity.
  const std::string walls = text + "[box]\nperiodic = [true, true, false]\n";
  const RunConfig walled =
      build_from_toml_string(walls, (fs::path(dir) / "in.toml").string(), options);
  EXPECT_DOUBLE_EQ(walled.simulation->system().box.length(2), 8.0);
  EXPECT_FALSE(walled.simulation->system().box.periodic(2));
  EXPECT_TRUE(walled.simulation->system().box.periodic(0));

  // An undeclared species in the file is refused.
  const std::string only_a = R"(
[[species]]
name = "A"
[particles]
source = "file"
file = "start.xyz"
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 10
)";
  const Error e = caught(
      [&] { build_from_toml_string(only_a, (fs::path(dir) / "in.toml").string(), options); });
  EXPECT_NE(e.message().find("holds species 'B', which no [[species]] defines"), std::string::npos)
      << e.message();
}

TEST(ConfigBuild, RandomInsertionAndMinimisation) {
  const std::string text = R"(
[system]
seed = 3
[[species]]
name = "A"
[particles]
source = "random"
count = 200
packing_fraction = 0.35
radius_distribution = "bidisperse"
radius = 0.5
large_radius = 0.7
large_fraction = 0.5
temperature = 0.5
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 12
[integrator]
style = "nve"
dt = 0.002
[minimize]
force_tolerance = 1e-3
max_steps = 20000
dt0 = 0.02
[run]
steps = 5
)";
  RunConfig config = build_input(text);
  Simulation& sim = *config.simulation;
  const ParticleData& p = sim.system().particles;
  ASSERT_EQ(p.n_local(), 200u);
  int large = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) large += p.radius[i] == 0.7;
  EXPECT_EQ(large, 100);
  EXPECT_TRUE(config.minimize.enabled);
  EXPECT_DOUBLE_EQ(config.minimize.fire.dt0, 0.02);
  EXPECT_DOUBLE_EQ(config.minimize.fire.dt_max, 0.2);  // default 10 dt0
  const MinimizeReport report = minimize_before_run(config);
  EXPECT_TRUE(report.fire.converged) << report.summary;
  EXPECT_LT(report.fire.max_force, 1e-3);
  EXPECT_LT(report.fire.energy, report.initial_energy);
  // Velocities are drawn again after FIRE zeroed them.
  EXPECT_NEAR(temperature(p, sim.system().constrained_dof), 0.5, 1e-12);
  EXPECT_NE(report.summary.find("converged"), std::string::npos);
  sim.run(config.steps);
  EXPECT_EQ(sim.system().step, 5u);

  // On a resume no minimisation is planned.
  BuildOptions resume;
  resume.resume = true;
  EXPECT_FALSE(build_input(text, resume).minimize.enabled);
}

TEST(ConfigBuild, AnalysesWriteTheirFilesAndResumeExactly) {
  const std::string text = R"(
[system]
seed = 5
[[species]]
name = "A"
[particles]
source = "lattice"
lattice = "fcc"
count = 256
number_density = 0.8
temperature = 1.0
[[pair]]
style = "lj"
epsilon = 1.0
sigma = 1.0
[integrator]
style = "nve"
dt = 0.004
[run]
steps = 40
[output.thermo]
every = 10
[analysis.rdf]
every = 5
start = 10
r_max = 2.5
bins = 50
[analysis.msd]
every = 5
fit_start = 0.04
fit_end = 0.16
[output.checkpoint]
file = "ck_{step}.bin"
every = 20
)";
  const std::string scratch = scratch_dir();
  const std::string dir_a = scratch + "/a";
  const std::string dir_b = scratch + "/b";
  BuildOptions a_options;
  a_options.output_directory = dir_a;
  RunConfig a = build_from_toml_string(text, "in.toml", a_options);
  a.simulation->run(40);
  // The checkpoint writer observes last, so the checkpoint of step 20 holds the step-20
  // samples of the analyses, which a resumed run does not take again.
  const std::vector<std::string> order = {"thermo", "rdf", "msd", "checkpoint"};
  ASSERT_EQ(a.simulation->observers().size(), order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    EXPECT_EQ(a.simulation->observers()[k]->name(), order[k]);
  const auto* rdf = dynamic_cast<const RdfObserver*>(a.simulation->observers()[1].get());
  const auto* msd = dynamic_cast<const MsdObserver*>(a.simulation->observers()[2].get());
  ASSERT_NE(rdf, nullptr);
  ASSERT_NE(msd, nullptr);
  EXPECT_EQ(rdf->accumulator().frames(), 7u);  // steps 10, 15, ..., 40
  EXPECT_EQ(msd->accumulator().frames(), 9u);  // steps 0, 5, ..., 40
  ASSERT_TRUE(msd->fit().has_value()) << msd->fit_error();
  EXPECT_GT(msd->fit()->diffusion, 0.0);

  // g(r) of a warm LJ fluid: nothing inside the core, a first peak above 1 near r = 1.1.
  const std::vector<double> g = rdf->accumulator().g_total();
  const std::vector<double> r = rdf->accumulator().r();
  double peak = 0, r_peak = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (r[k] < 0.8) {
      EXPECT_EQ(g[k], 0.0) << r[k];
    }
    if (g[k] > peak) {
      peak = g[k];
      r_peak = r[k];
    }
  }
  EXPECT_GT(peak, 1.5);
  EXPECT_NEAR(r_peak, 1.1, 0.15);

  // Resume: a second simulation from the same input continues from the step-20 checkpoint
  // and writes the same analysis files.
  BuildOptions b_options;
  b_options.output_directory = dir_b;
  b_options.resume = true;
  // A resume continues the files it finds (cut back to their length at the checkpoint), so
  // it needs them: into an empty directory it is refused, naming the file.
  try {
    RunConfig refused = build_from_toml_string(text, "in.toml", b_options);
    refused.simulation->load_state(read_checkpoint(dir_a + "/ck_20.bin"));
    ADD_FAILURE() << "a resume without its thermo file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("thermo.csv' is missing"), std::string::npos) << e.what();
  }
  fs::copy_file(dir_a + "/thermo.csv", dir_b + "/thermo.csv");
  RunConfig b = build_from_toml_string(text, "in.toml", b_options);
  b.simulation->load_state(read_checkpoint(dir_a + "/ck_20.bin"));
  b.simulation->run(20, false);
  for (const char* file : {"rdf.csv", "msd.csv", "msd_fit.csv"}) {
    const std::string in_a = read_text(dir_a + "/" + file);
    EXPECT_FALSE(in_a.empty()) << file;
    EXPECT_EQ(in_a, read_text(dir_b + "/" + file)) << file;
  }
  EXPECT_EQ(read_text(dir_a + "/rdf.csv").substr(0, 9), "r,g_total");
}

TEST(ConfigBuild, FromAFileOnDisk) {
  const std::string dir = scratch_dir();
  const std::string path = dir + "/input.toml";
  {
    std::ofstream out(path);
    out << "[[species]]\nname = \"A\"\n[particles]\nsource = \"lattice\"\nlattice = \"sc\"\n"
           "count = 27\nnumber_density = 0.5\n[integrator]\nstyle = \"nve\"\ndt = 0.01\n"
           "[run]\nsteps = 3\n[output]\ndirectory = \""
        << dir << "/out\"\n";
  }
  const RunConfig config = build_from_toml_file(path);
  EXPECT_EQ(config.input_path, path);
  EXPECT_EQ(config.simulation->system().particles.n_local(), 27u);
  EXPECT_TRUE(fs::is_directory(dir + "/out"));
  // Output files are created at their first write, not at build time: a run whose set-up
  // check fails leaves the files of an earlier run in the same directory untouched.
  EXPECT_FALSE(fs::exists(dir + "/out/thermo.csv"));
}
