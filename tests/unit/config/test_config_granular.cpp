// The DEM part of the input ([granular], [[granular.material]], [[wall]], [gravity],
// [[substrate]], frozen species, insertion regions): every bad value gives one Error saying
// what and where (file:line:key), the physics checks of setup() (time step against the contact
// time, wall geometry) stop a run before step 0, and a small valid input builds and runs.
// Each test changes one thing in a good input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "mesopart/simulation/run_bounds.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;
using namespace mesopart::config_test;

namespace {

// 20 grains above a frozen hexagonal sheet (5 x 4 spheres on the periodic 5 x 5 base), under
// gravity, Hertz-Mindlin with friction. Reduced units: r = 0.5, m = 1 (rho = 1.90986), E = 1e5,
// nu = 0.3, so the Rayleigh time is pi r sqrt(rho / G) / (0.1631 nu + 0.8766) = 0.0119596 and
// the largest dt the set-up accepts is 0.2 of it, 0.00239192.
const std::string kGrains = R"([system]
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
mu_k = 0.4

[integrator]
style = "nve_sphere"
dt = 0.001

[run]
steps = 10
)";

/// A lid above the grains (the insertion region ends at z = 9.5, so no grain reaches it).
const std::string kLid = R"(
[[wall]]
name = "lid"
point = [0.0, 0.0, 10.0]
normal = [0.0, 0.0, -1.0]
young = 1.0e5
)";

/// `text` (kGrains by default) with the first `from` replaced by `to`.
std::string with(const std::string& from, const std::string& to, std::string text = kGrains) {
  return replace_first(std::move(text), from, to);
}

/// The comma-separated fields of one CSV line.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

/// The granular input with its [granular] table and material inserted before [integrator]
/// replaced by `granular` (kGrains keeps them just above [integrator]).
std::string with_granular(const std::string& granular) {
  const std::size_t from = kGrains.find("[granular]");
  const std::size_t to = kGrains.find("[integrator]");
  return kGrains.substr(0, from) + granular + "\n" + kGrains.substr(to);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// A valid input

TEST(ConfigGranular, MinimalInputBuildsSetsUpAndRuns) {
  RunConfig config = build_input(kGrains);
  Simulation& sim = *config.simulation;
  const System& system = sim.system();
  // 5 x 4 substrate spheres first (tags 0..19), then the 20 grains.
  ASSERT_EQ(system.particles.n_local(), 40u);
  ASSERT_NO_THROW(sim.setup());
  ASSERT_EQ(sim.setup_notes().size(), 1u);
  EXPECT_EQ(sim.setup_notes()[0],
            "granular: Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766) of species "
            "'grain' (r = 0.5, rho = 1.91): 0.012; dt = 0.001 is 0.0836 of it (limit 0.2)");

  const ParticleData& p = system.particles;
  std::vector<Vec3> base_start;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.species[i] == 1) base_start.push_back(p.x[i]);
  ASSERT_EQ(base_start.size(), 20u);
  sim.run(10);
  EXPECT_EQ(system.step, 10u);
  EXPECT_NEAR(system.time, 0.01, 1e-15);
  // Nothing touches in 10 steps: each grain falls freely (v_z = g t exactly, by velocity
  // Verlet), and the frozen sheet neither moves nor spins.
  std::size_t grains = 0, base = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (p.species[i] == 0) {
      ++grains;
      EXPECT_NEAR(p.v[i].z, -0.01, 1e-12) << "tag " << p.tag[i];
      EXPECT_EQ(p.v[i].x, 0.0);
      EXPECT_EQ(norm2(p.omega[i]), 0.0);
    } else {
      EXPECT_EQ(norm2(p.v[i]), 0.0) << "tag " << p.tag[i];
      EXPECT_EQ(norm2(p.omega[i]), 0.0);
      EXPECT_EQ(p.x[i].z, 0.0);
      ++base;
    }
  }
  EXPECT_EQ(grains, 20u);
  EXPECT_EQ(base, 20u);
}

TEST(ConfigGranular, MinimalInputWithALidAndOutputsRuns) {
  const std::string text = kGrains + kLid +
                           "\n[output.walls]\nevery = 5\n\n[output.contacts]\nevery = 5\n"
                           "\n[output.substrates]\nevery = 5\n\n[analysis.granular]\nevery = 5\n"
                           "histogram_file = \"coordination_histogram.csv\"\n";
  BuildOptions options;
  options.output_directory = scratch_dir();
  RunConfig config = build_input(text, options);
  ASSERT_NO_THROW(config.simulation->setup());
  config.simulation->run(10);  // run() flushes the writers at its end
  auto lines = [&](const std::string& file) {
    std::ifstream in(std::filesystem::path(options.output_directory) / file);
    std::vector<std::string> out;
    std::string line;
    while (std::getline(in, line)) out.push_back(line);
    return out;
  };
  const auto walls = lines("walls.csv");
  ASSERT_EQ(walls.size(), 4u);  // header + steps 0, 5, 10
  EXPECT_EQ(walls[0], "step,time,wall,position,fx,fy,fz,normal_force,stress,contacts");
  // Wall 0 (the lid, normal -z at z = 10): position = point . n = -10, untouched (the zero
  // normal force may be written "-0": compare numbers, not text).
  const std::vector<std::string> lid = split(walls[3]);
  ASSERT_EQ(lid.size(), 10u);
  EXPECT_EQ(lid[0], "10");
  EXPECT_EQ(std::stod(lid[1]), 0.01);
  EXPECT_EQ(lid[2], "lid");  // the wall by its name
  EXPECT_EQ(std::stod(lid[3]), -10.0);
  for (int k = 4; k < 9; ++k) EXPECT_EQ(std::stod(lid[k]), 0.0) << k;
  EXPECT_EQ(lid[9], "0");
  const auto substrates = lines("substrates.csv");
  ASSERT_EQ(substrates.size(), 4u);  // one frozen species: one row per sample
  EXPECT_EQ(substrates[0], "step,time,species,z_mean,fx,fy,fz,stress_z,gap,strain");
  EXPECT_EQ(substrates[1], "0,0,base,0,0,0,0,0,nan,nan");
  const auto granular = lines("granular.csv");
  ASSERT_EQ(granular.size(), 4u);
  EXPECT_EQ(granular[0],
            "step,time,kinetic_energy,translational_ke,rotational_ke,packing_fraction,"
            "mean_coordination,counted,contacts,mean_coordination_without_rattlers,rattlers");
  // At rest, apart, at step 0: no energy, 20 counted grains with no contacts, all of them
  // rattlers. phi: 20 spheres of 0.5236 in the 5 x 5 x 10.5 box (the sheet is not counted).
  const std::vector<std::string> first = split(granular[1]);
  ASSERT_EQ(first.size(), 11u);
  EXPECT_EQ(first[0], "0");
  for (int k = 1; k < 5; ++k) EXPECT_EQ(std::stod(first[k]), 0.0) << k;
  EXPECT_NEAR(std::stod(first[5]), 20 * (4.0 / 3.0) * std::numbers::pi * 0.125 / (5 * 5 * 10.5),
              1e-9);
  EXPECT_EQ(std::stod(first[6]), 0.0);
  EXPECT_EQ(first[7], "20");
  EXPECT_EQ(first[8], "0");
  EXPECT_EQ(std::stod(first[9]), 0.0);
  EXPECT_EQ(first[10], "20");
  const auto histogram = lines("coordination_histogram.csv");
  ASSERT_GE(histogram.size(), 2u);
  EXPECT_EQ(histogram[0], "step,time,z,count");
  EXPECT_EQ(histogram[1], "0,0,0,20");  // 20 counted grains, none touching
  const auto contacts = lines("contacts.csv");
  ASSERT_EQ(contacts.size(), 1u);  // nothing touches: the header only
  EXPECT_EQ(contacts[0], "step,time,tag_i,partner,px,py,pz,nx,ny,nz,overlap,fn,ftx,fty,ftz");
}

// ---------------------------------------------------------------------------------------------
// [[granular.material]] values

TEST(ConfigGranular, PoissonRatioMustLieInMinusOneToOneHalf) {
  for (const std::string value : {"0.5", "-1.0", "0.7"}) {
    const std::string text = with("poisson = 0.3", "poisson = " + value);
    const Error e = caught([&] { build_input(text); });
    EXPECT_EQ(e.where(), at_line(text, "poisson = " + value, "granular.material[0].poisson"));
    EXPECT_EQ(e.message(),
              "granular.material[0].poisson = " + std::string(value == "-1.0" ? "-1" : value) +
                  " is out of range: must be in (-1, 0.5)");
  }
  EXPECT_NO_THROW(build_input(with("poisson = 0.3", "poisson = 0.49")));
  EXPECT_NO_THROW(build_input(with("poisson = 0.3", "poisson = -0.5")));
}

TEST(ConfigGranular, YoungsModulusMustBePositive) {
  for (const std::string value : {"0.0", "-3.0e9"}) {
    const std::string text = with("young = 1.0e5", "young = " + value);
    const Error e = caught([&] { build_input(text); });
    EXPECT_EQ(e.where(), at_line(text, "young = " + value, "granular.material[0].young"));
    EXPECT_EQ(e.message(),
              "granular.material[0].young = " + std::string(value == "0.0" ? "0" : "-3000000000") +
                  " is out of range: must be > 0");
  }
}

TEST(ConfigGranular, YoungsModulusIsRequired) {
  const std::string text = with("young = 1.0e5\n", "");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "[[granular.material]]", "granular.material[0].young"));
  EXPECT_EQ(e.message(), "missing required key 'granular.material[0].young'");
}

TEST(ConfigGranular, RestitutionMustLieInZeroToOne) {
  for (const std::string value : {"0.0", "1.5"}) {
    const std::string text = with("restitution = 0.5", "restitution = " + value);
    const Error e = caught([&] { build_input(text); });
    EXPECT_EQ(e.where(),
              at_line(text, "restitution = " + value, "granular.material[0].restitution"));
    EXPECT_EQ(e.message(),
              "granular.material[0].restitution = " + std::string(value == "0.0" ? "0" : "1.5") +
                  " is out of range: must be in (0, 1]");
  }
  EXPECT_NO_THROW(build_input(with("restitution = 0.5", "restitution = 1.0")));
}

TEST(ConfigGranular, KineticFrictionMayNotExceedStaticFriction) {
  const std::string text = with("mu_k = 0.4", "mu_k = 0.6");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "mu_k = 0.6", "granular.material[0].mu_k"));
  EXPECT_EQ(e.message(), "granular.material[0].mu_k = 0.6 exceeds mu_s = 0.5");
  EXPECT_EQ(e.hint(), "kinetic friction cannot exceed static friction");
  EXPECT_NO_THROW(build_input(with("mu_k = 0.4", "mu_k = 0.5")));
  // mu_k defaults to mu_s, so mu_s alone is a single friction coefficient.
  EXPECT_NO_THROW(build_input(with("mu_k = 0.4\n", "")));
}

TEST(ConfigGranular, EverySpeciesNeedsAMaterial) {
  const std::string text = with("species = [\"grain\", \"base\"]", "species = [\"grain\"]");
  const Error e = caught([&] { build_input(text); });
  // The check is on the [granular] table: it points at its material array.
  EXPECT_EQ(e.where().substr(0, 8), "in.toml:") << e.where();
  EXPECT_NE(e.where().find(":granular.material"), std::string::npos) << e.where();
  EXPECT_EQ(e.message(),
            "species 'base' has no [[granular.material]]: every species needs young, poisson, "
            "restitution and friction");
  EXPECT_NE(e.hint().find("species = [\"base\"]"), std::string::npos) << e.hint();
}

TEST(ConfigGranular, ASpeciesMayHaveOnlyOneMaterial) {
  const std::string text = with("[integrator]",
                                "[[granular.material]]\nspecies = \"base\"\nyoung = 2.0e5\n\n"
                                "[integrator]");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(),
            at_line(text, "species = \"base\"\nyoung = 2.0e5", "granular.material[1].species"));
  EXPECT_EQ(e.message(),
            "species 'base' has a second [[granular.material]] (the first at " +
                at_line(text, "species = [\"grain\", \"base\"]", "granular.material[0].species") +
                ")");
}

TEST(ConfigGranular, HookeNeedsKnAndHertzRefusesIt) {
  {
    const std::string text = with("normal = \"hertz\"", "normal = \"hooke\"");
    const Error e = caught([&] { build_input(text); });
    EXPECT_EQ(e.where(), at_line(text, "[granular]", "granular.kn"));
    EXPECT_EQ(e.message(), "missing required key 'granular.kn'");
  }
  {
    const std::string text = with("normal = \"hertz\"", "normal = \"hertz\"\nkn = 1.0e4");
    const Error e = caught([&] { build_input(text); });
    EXPECT_EQ(e.where(), at_line(text, "kn = 1.0e4", "granular.kn"));
    EXPECT_EQ(e.message(),
              "'granular.kn' is not allowed here: it is used only with normal = \"hooke\" "
              "(the hertz law takes its stiffness from young and poisson)");
  }
}

// ---------------------------------------------------------------------------------------------
// [[wall]]

TEST(ConfigGranular, WallNeedsAGranularTable) {
  const std::string text = with_granular("") + kLid;
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "name = \"lid\"", "wall[0].name"));
  EXPECT_EQ(e.message(), "[[wall]] needs the contact law of a [granular] table");
}

TEST(ConfigGranular, WallNormalMayNotBeZero) {
  const std::string text =
      kGrains + with("normal = [0.0, 0.0, -1.0]", "normal = [0.0, 0.0, 0.0]", kLid);
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "normal = [0.0, 0.0, 0.0]", "wall[0].normal"));
  EXPECT_EQ(e.message(), "wall[0].normal is the zero vector");
}

TEST(ConfigGranular, WallMaterialIsCheckedLikeAParticleMaterial) {
  const std::string text =
      kGrains + with("young = 1.0e5", "young = 1.0e5\nmu_s = 0.2\nmu_k = 0.3", kLid);
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "mu_k = 0.3", "wall[0].mu_k"));
  EXPECT_EQ(e.message(), "wall[0].mu_k = 0.3 exceeds mu_s = 0.2");
}

TEST(ConfigGranular, WallsThatCrossAreRefusedAtSetUpNamingBoth) {
  // The floor faces up at z = 6, the ceiling down at z = 2: they overlap by 4.
  const std::string walls = R"(
[[wall]]
name = "floor"
point = [0.0, 0.0, 6.0]
normal = [0.0, 0.0, 1.0]
young = 1.0e5

[[wall]]
name = "ceiling"
point = [0.0, 0.0, 2.0]
normal = [0.0, 0.0, -1.0]
young = 1.0e5
)";
  RunConfig config = build_input(kGrains + walls);  // the geometry is a set-up check
  const Error e = caught([&] { config.simulation->setup(); });
  EXPECT_EQ(e.where(), "wall.floor");
  EXPECT_EQ(e.message(),
            "walls that cross: 'floor' and 'ceiling' face each other with a gap of -4 (<= 0), "
            "leaving no room for particles");
  // In the right order (floor at 2, ceiling at 9.9 above every grain) the same walls pass.
  std::string ok = with("point = [0.0, 0.0, 6.0]", "point = [0.0, 0.0, 0.6]", walls);
  ok = with("point = [0.0, 0.0, 2.0]", "point = [0.0, 0.0, 9.9]", ok);
  RunConfig good = build_input(kGrains + ok);
  EXPECT_NO_THROW(good.simulation->setup());
}

TEST(ConfigGranular, ParticleOverlappingAWallAtTheStartIsNamedByTag) {
  // Three grains from a file; the one with tag 9 sits 0.45 above a floor at z = 1, overlapping
  // it by 0.05 (10% of its radius; the check allows 1%).
  const std::string dir = scratch_dir();
  const std::string file = (std::filesystem::path(dir) / "grains.xyz").string();
  {
    std::ofstream out(file);
    out << "3\nLattice=\"6 0 0 0 6 0 0 0 6\" Properties=id:I:1:species:S:1:pos:R:3 "
           "pbc=\"T T F\"\n"
           "4 grain 1.0 1.0 3.0\n"
           "9 grain 3.0 3.0 1.45\n"
           "12 grain 5.0 5.0 4.0\n";
  }
  const std::string text = R"([[species]]
name = "grain"
radius = 0.5

[particles]
source = "file"
file = ")" + file + R"("
temperature = 0.0

[granular]
[[granular.material]]
species = "grain"
young = 1.0e5

[[wall]]
name = "floor"
point = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, 1.0]
young = 1.0e5

[integrator]
style = "nve_sphere"
dt = 0.001

[run]
steps = 10
)";
  BuildOptions options;
  options.output_directory = dir;  // keep the particle file (build_input would clear dir)
  RunConfig config = build_input(text, options);
  const Error e = caught([&] { config.simulation->setup(); });
  EXPECT_EQ(e.where(), "wall.floor");
  EXPECT_EQ(e.message(),
            "particle tag 9 overlaps wall 'floor' by 0.05 at the start, more than 1% of its "
            "radius 0.5");
  // At z = 1.4999 the overlap is 1e-4, 0.02% of the radius: accepted.
  {
    std::ofstream out(file);
    out << "3\nLattice=\"6 0 0 0 6 0 0 0 6\" Properties=id:I:1:species:S:1:pos:R:3 "
           "pbc=\"T T F\"\n"
           "4 grain 1.0 1.0 3.0\n"
           "9 grain 3.0 3.0 1.4999\n"
           "12 grain 5.0 5.0 4.0\n";
  }
  RunConfig touching = build_input(text, options);
  EXPECT_NO_THROW(touching.simulation->setup());
}

// ---------------------------------------------------------------------------------------------
// [[substrate]], frozen species, the integrator

TEST(ConfigGranular, SubstrateSpeciesMustBeFrozen) {
  const std::string text = with("species = \"base\"\nz = 0.0", "species = \"grain\"\nz = 0.0");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "species = \"grain\"\nz", "substrate[0].species"));
  EXPECT_EQ(e.message(),
            "substrate[0].species = \"grain\": a substrate is made of fixed spheres, but species "
            "'grain' is not frozen");
  EXPECT_EQ(e.hint(), "set frozen = true in the [[species]] table of 'grain'");
}

TEST(ConfigGranular, SubstrateBeyondTheMemoryIsRefusedBeforeItIsPlaced) {
  // 1 MB holds ~6000 particles; spheres of radius 1e-3 on the 5 x 5 base would be ~7 million.
  struct Uncap {
    ~Uncap() { cap_available_memory(std::nullopt); }
  } uncap;
  cap_available_memory(1e6);
  const std::string text = with("species = \"base\"\nz = 0.0",
                                "species = \"base\"\nz = 0.0\nradius = 1.0e-3");
  const Error e = caught([&] { build_input(text); });
  EXPECT_TRUE(std::regex_match(e.message(),
                               std::regex("the sheet would hold 7.22e\\+06 spheres, but only "
                                          "[0-9]+ fit in the memory this process can allocate")))
      << e.message();
  EXPECT_EQ(e.hint(), "use larger spheres, a larger spacing or a smaller region");
  cap_available_memory(std::nullopt);
  EXPECT_NO_THROW(build_input(kGrains));
}

TEST(ConfigGranular, FrozenSpeciesNeedsTheSphereIntegrator) {
  const std::string text = with("style = \"nve_sphere\"", "style = \"nve\"");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "style = \"nve\"", "integrator.style"));
  EXPECT_EQ(e.message(),
            "species 'base' is frozen, which only integrator.style = \"nve_sphere\" honours");
}

TEST(ConfigGranular, MoveVelocityOnlyForAFrozenSpecies) {
  const std::string text =
      with("mass = 1.0\n", "mass = 1.0\nmove_velocity = [0.0, 0.0, -0.1]\n");  // the grain
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "move_velocity", "species[0].move_velocity"));
  EXPECT_EQ(e.message(),
            "'species[0].move_velocity' is not allowed here: only a frozen species (frozen = "
            "true) moves at a prescribed velocity");
  const std::string start = with("mass = 1.0\n", "mass = 1.0\nmove_start = 0.5\n");
  const Error s = caught([&] { build_input(start); });
  EXPECT_EQ(s.where(), at_line(start, "move_start", "species[0].move_start"));
  // On the frozen species both are accepted, and the sheet then moves.
  RunConfig config = build_input(with(
      "frozen = true\n", "frozen = true\nmove_velocity = [0.0, 0.0, 0.5]\nmove_start = 0.0\n"));
  config.simulation->setup();
  config.simulation->run(4);
  const ParticleData& p = config.simulation->system().particles;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.species[i] == 1) {
      EXPECT_EQ(p.v[i].z, 0.5);
      EXPECT_NEAR(p.x[i].z, 4 * 0.001 * 0.5, 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------
// [particles] insertion region

TEST(ConfigGranular, RegionLoNeedsRegionHi) {
  const std::string text = with("region_hi = [5.0, 5.0, 9.5]\n", "");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "region_lo", "particles.region_lo"));
  EXPECT_EQ(e.message(), "particles.region_lo and particles.region_hi go together");
}

TEST(ConfigGranular, RegionHiMustExceedRegionLo) {
  const std::string text = with("region_hi = [5.0, 5.0, 9.5]", "region_hi = [5.0, 5.0, 1.0]");
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "region_hi", "particles.region_hi"));
  EXPECT_EQ(e.message(),
            "particles.region_hi must exceed particles.region_lo on every axis (z: 1 <= 1)");
}

TEST(ConfigGranular, InsertionThatCannotFitSaysHowManyItPlaced) {
  std::string text = with("count = 20", "count = 500");
  text =
      with("region_hi = [5.0, 5.0, 9.5]", "region_hi = [5.0, 5.0, 9.5]\nmax_attempts = 200", text);
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "source", "particles.source"));
  const std::regex placed(
      "placed ([0-9]+) of 500 spheres before giving up after 200 failed attempts in a row: "
      "packing fraction 1\\.23 is too high for random insertion \\(nothing was added\\)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(e.message(), m, placed)) << e.message();
  const int n = std::stoi(m[1].str());
  EXPECT_GT(n, 20);  // the region holds many, but far from 500
  EXPECT_LT(n, 500);
}

// ---------------------------------------------------------------------------------------------
// The time-step check of setup()

TEST(ConfigGranular, TimeStepAboveAFifthOfTheRayleighTimeIsRefusedAtSetUp) {
  const std::string text = with("dt = 0.001", "dt = 0.005");
  RunConfig config = build_input(text);  // building does not know the contact time
  const Error e = caught([&] { config.simulation->setup(); });
  EXPECT_EQ(e.where(), "integrator.dt");
  // 0.005 / 0.0119596 = 0.418
  EXPECT_EQ(e.message(),
            "time step dt = 0.005 is 0.418 x the shortest contact time: above the safe 0.2 "
            "(Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766) of species 'grain' (r = "
            "0.5, rho = 1.91): 0.012)");
  // The limit 0.2 x 0.0119596 = 0.00239, and half of it to use.
  EXPECT_EQ(e.hint(),
            "use dt <= 0.00239, e.g. dt = 0.0012; or make the contacts softer (smaller young or "
            "kn) if the physics allows");
  EXPECT_FALSE(config.simulation->is_set_up());

  // Just below the limit it passes, and the log note gives the share.
  RunConfig below = build_input(with("dt = 0.001", "dt = 0.00239"));
  ASSERT_NO_THROW(below.simulation->setup());
  ASSERT_EQ(below.simulation->setup_notes().size(), 1u);
  EXPECT_NE(below.simulation->setup_notes()[0].find("dt = 0.00239 is 0.2 of it (limit 0.2)"),
            std::string::npos)
      << below.simulation->setup_notes()[0];
  // Just above it does not.
  RunConfig above = build_input(with("dt = 0.001", "dt = 0.0024"));
  EXPECT_THROW(above.simulation->setup(), Error);
}

TEST(ConfigGranular, HookeTimeStepIsCheckedAgainstATenthOfTheContactTime) {
  // k_n = 1e4, grain-grain m* = 0.5, e = 0.5 (zeta = 0.21545): t_c = pi / sqrt(k_n / m* (1 -
  // zeta^2)) = 0.0227487, so dt <= 0.00227487.
  const std::string hooke = with("normal = \"hertz\"", "normal = \"hooke\"\nkn = 1.0e4");
  RunConfig config = build_input(with("dt = 0.001", "dt = 0.0023", hooke));
  const Error e = caught([&] { config.simulation->setup(); });
  EXPECT_EQ(e.where(), "integrator.dt");
  EXPECT_EQ(e.message(),
            "time step dt = 0.0023 is 0.101 x the shortest contact time: above the safe 0.1 "
            "(hooke contact time pi / sqrt(k_n / m* (1 - zeta^2)) of species 'grain' and "
            "'grain' (k_n = 1e+04, m* = 0.5, zeta = 0.2155): 0.0227)");
  EXPECT_EQ(e.hint(),
            "use dt <= 0.00227, e.g. dt = 0.00114; or make the contacts softer (smaller young or "
            "kn) if the physics allows");
  RunConfig ok = build_input(with("dt = 0.001", "dt = 0.0022", hooke));
  EXPECT_NO_THROW(ok.simulation->setup());
}

// ---------------------------------------------------------------------------------------------
// DEM outputs and analyses

TEST(ConfigGranular, WallOutputNeedsAWall) {
  const std::string text = kGrains + "\n[output.walls]\nevery = 10\n";
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "every = 10", "output.walls.every"));
  EXPECT_EQ(e.message(), "[output.walls] needs at least one [[wall]]");
}

TEST(ConfigGranular, GranularAnalysisRegionIsChecked) {
  const std::string text =
      kGrains + "\n[analysis.granular]\nregion_lo = [0.0, 0.0, 2.0]\nregion_hi = [5.0, 0.0, 9.0]\n";
  const Error e = caught([&] { build_input(text); });
  EXPECT_EQ(e.where(), at_line(text, "region_hi = [5.0, 0.0", "analysis.granular.region_hi"));
  EXPECT_EQ(e.message(),
            "analysis.granular.region_hi must exceed analysis.granular.region_lo on every axis");
}
