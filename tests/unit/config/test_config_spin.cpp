// Initial spins ([[species]] and [particles] omega), element symbols ([[species]] element) and
// the columns of a particle file: a sphere started spinning has its spin at step 0, writes it to
// the trajectory and starts from that trajectory with it again; bad values are refused where
// they are given.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config_test_util.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;
using namespace mesopart::config_test;
namespace fs = std::filesystem;

namespace {

// Eight grains far apart on a lattice (no contacts), so each keeps its spin.
const std::string kSpinning = R"([[species]]
name = "grain"
radius = 0.5
omega = [0.0, 0.0, 3.5]

[[species]]
name = "ball"
radius = 0.5
element = "Fe"

[particles]
source = "lattice"
lattice = "sc"
species = ["grain", "ball"]
composition = [1.0, 1.0]
count = 8
number_density = 0.01

[granular]
[[granular.material]]
species = ["grain", "ball"]
young = 1.0e5

[integrator]
style = "nve_sphere"
dt = 0.001

[output.trajectory]
every = 5

[run]
steps = 10
)";

std::vector<Frame> read_all(const std::string& path) {
  ExtxyzReader reader(path);
  std::vector<Frame> frames;
  Frame frame;
  while (reader.next(frame)) frames.push_back(frame);
  return frames;
}

}  // namespace

TEST(ConfigSpin, SpeciesSpinAtStepZeroInTheTrajectoryAndBackFromIt) {
  const std::string dir = scratch_dir();
  BuildOptions options;
  options.output_directory = dir;
  RunConfig config = build_input(kSpinning, options);
  Simulation& sim = *config.simulation;
  const ParticleData& p = sim.system().particles;
  int spinning = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const bool grain = sim.system().species[p.species[i]].name == "grain";
    EXPECT_EQ(p.omega[i], grain ? (Vec3{0, 0, 3.5}) : Vec3{}) << i;
    spinning += grain;
  }
  EXPECT_EQ(spinning, 4);
  sim.run(config.steps);

  const std::vector<Frame> frames = read_all((fs::path(dir) / "trajectory.xyz").string());
  ASSERT_EQ(frames.size(), 3u);  // steps 0, 5, 10
  for (const Frame& f : frames) {
    ASSERT_TRUE(f.has_omega);
    ASSERT_TRUE(f.has_species_name);
    for (std::size_t i = 0; i < f.x.size(); ++i)
      EXPECT_EQ(f.omega[i], f.species[i] == "grain" ? (Vec3{0, 0, 3.5}) : Vec3{});
  }

  // The trajectory's last frame as input: the spins come from its omega column (the grains'
  // [[species]] omega is gone from this input, so only the file can give it).
  std::string again = replace_first(kSpinning, "omega = [0.0, 0.0, 3.5]\n", "");
  again = replace_first(again, R"(source = "lattice"
lattice = "sc"
species = ["grain", "ball"]
composition = [1.0, 1.0]
count = 8
number_density = 0.01)",
                        "source = \"file\"\nfile = \"" +
                            (fs::path(dir) / "trajectory.xyz").string() + "\"\nframe = -1");
  BuildOptions elsewhere;
  elsewhere.output_directory = (fs::path(dir) / "again").string();
  RunConfig from_file = build_input(again, elsewhere);
  const System& s = from_file.simulation->system();
  ASSERT_EQ(s.particles.n_local(), 8u);
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    EXPECT_EQ(s.particles.omega[i],
              s.species[s.particles.species[i]].name == "grain" ? (Vec3{0, 0, 3.5}) : Vec3{});
}

TEST(ConfigSpin, ParticlesOmegaOverridesTheSpecies) {
  const std::string text =
      replace_first(kSpinning, "number_density = 0.01\n", "number_density = 0.01\nomega = [1.0, -2.0, 0.5]\n");
  RunConfig config = build_input(text);
  const ParticleData& p = config.simulation->system().particles;
  for (std::size_t i = 0; i < p.n_local(); ++i) EXPECT_EQ(p.omega[i], (Vec3{1.0, -2.0, 0.5}));
}

TEST(ConfigSpin, SpinWithAnIntegratorThatDoesNotTurnIsRefused) {
  std::string text = replace_first(kSpinning, "[granular]\n[[granular.material]]\nspecies = [\"grain\", \"ball\"]\nyoung = 1.0e5\n", "");
  text = replace_first(text, "style = \"nve_sphere\"", "style = \"nve\"");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "omega = [0.0", "species[0].omega"));
  EXPECT_EQ(e.message(),
            "species[0].omega gives species 'grain' a spin, but style = \"nve\" does not turn "
            "spheres");
}

TEST(ConfigSpin, FrozenSpeciesCannotSpin) {
  const std::string text =
      replace_first(kSpinning, "omega = [0.0, 0.0, 3.5]", "frozen = true\nomega = [0.0, 0.0, 3.5]");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "omega = [0.0", "species[0].omega"));
  EXPECT_NE(e.message().find("not allowed here: a frozen species does not turn"),
            std::string::npos)
      << e.what();
}

TEST(ConfigSpin, ElementMustBeAnElementSymbol) {
  const std::string text = replace_first(kSpinning, "element = \"Fe\"", "element = \"iron\"");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "element = ", "species[1].element"));
  EXPECT_EQ(e.message(), "species[1].element = \"iron\" is not a chemical element symbol");
}

TEST(ConfigSpin, TrajectoryNamesSpeciesAndWritesTheirElements) {
  const std::string dir = scratch_dir();
  BuildOptions options;
  options.output_directory = dir;
  RunConfig config = build_input(kSpinning, options);
  config.simulation->run(0);
  std::ifstream in(fs::path(dir) / "trajectory.xyz");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // grain: not a symbol, so H; ball: its element.
  EXPECT_NE(text.find(" H "), std::string::npos);
  EXPECT_NE(text.find(" grain\n"), std::string::npos);
  EXPECT_NE(text.find(" Fe "), std::string::npos);
  EXPECT_NE(text.find(" ball\n"), std::string::npos);
  EXPECT_NE(text.find("omega:R:3:species_name:S:1"), std::string::npos);
}

/// kSpinning with its particles read from `file` instead of a lattice.
std::string with_file_start(const std::string& file) {
  return replace_first(kSpinning, R"(source = "lattice"
lattice = "sc"
species = ["grain", "ball"]
composition = [1.0, 1.0]
count = 8
number_density = 0.01)",
                       "source = \"file\"\nfile = \"" + file + "\"");
}

TEST(ConfigSpin, FileColumnThatWouldBeLostIsRefusedUnlessIgnored) {
  const std::string dir = scratch_dir();
  const std::string file = (fs::path(dir) / "charged.xyz").string();
  {
    std::ofstream out(file);
    out << "2\nLattice=\"20 0 0 0 20 0 0 0 20\" Properties=species:S:1:pos:R:3:charges:R:1:"
           "forces:R:3 pbc=\"T T T\"\n"
           "grain 1 1 1 0.5 0 0 0\n"
           "grain 5 5 5 -0.5 0 0 0\n";
  }
  std::string text = with_file_start(file);
  BuildOptions options;
  options.output_directory = dir;
  const Error e = caught([&] { build_input(text, options); });
  EXPECT_EQ(e.where(), file + ":2");
  EXPECT_NE(e.message().find("column 'charges' of '" + file + "' is not used"),
            std::string::npos)
      << e.what();
  EXPECT_NE(e.hint().find("ignore_columns = [\"charges\"]"), std::string::npos) << e.hint();
  // Listed, it is accepted (forces are derived and never refused); an unknown name is refused.
  const std::string ok = replace_first(text, "source = \"file\"",
                                       "source = \"file\"\nignore_columns = [\"charges\"]");
  RunConfig config = build_input(ok, options);
  EXPECT_EQ(config.simulation->system().particles.n_local(), 2u);
  // A file without its own omega column starts with the species' spin.
  EXPECT_EQ(config.simulation->system().particles.omega[1], (Vec3{0, 0, 3.5}));
  const std::string typo = replace_first(text, "source = \"file\"",
                                         "source = \"file\"\nignore_columns = [\"charge\"]");
  const Error t = caught([&] { build_input(typo, options); });
  EXPECT_EQ(t.where(), at_line(typo, "ignore_columns", "particles.ignore_columns"));
}

TEST(ConfigSpin, FileBodyColumnIsRefusedUnlessIgnored) {
  // The reader keeps the body column (for fibre analyses of trajectories); a file start must
  // still refuse it, since particles read from a file are free spheres.
  const std::string dir = scratch_dir();
  const std::string file = (fs::path(dir) / "members.xyz").string();
  {
    std::ofstream out(file);
    out << "2\nLattice=\"20 0 0 0 20 0 0 0 20\" Properties=species:S:1:pos:R:3:body:I:1 "
           "pbc=\"T T T\"\n"
           "grain 1 1 1 0\n"
           "grain 5 5 5 0\n";
  }
  std::string text = with_file_start(file);
  BuildOptions options;
  options.output_directory = dir;
  const Error e = caught([&] { build_input(text, options); });
  EXPECT_NE(e.message().find("column 'body' of '" + file + "' is not used"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("body membership"), std::string::npos) << e.what();
  const std::string ok =
      replace_first(text, "source = \"file\"", "source = \"file\"\nignore_columns = [\"body\"]");
  EXPECT_EQ(build_input(ok, options).simulation->system().particles.n_local(), 2u);
}
