// [event_driven] inputs: hard spheres compressed to their packing fraction and hard cubes on
// the lattice start build and run their schedule (thermo rows, Z, the files), and bad inputs
// name file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "mesopart/simulation/config_event_driven.hpp"

using namespace mesopart;
using namespace mesopart::config_test;

namespace {

const std::string kSpheres = R"([system]
seed = 3

[event_driven]
shape = "sphere"
count = 200
packing_fraction = 0.35
temperature = 1.0
time = 2.0
sample_every = 0.5

[event_driven.rdf]
r_max = 2.0

[event_driven.msd]
fit_start = 0.5
fit_end = 2.0
)";

EventDrivenConfig build_text(const std::string& text) {
  return build_event_driven_from_toml_string(text, "in.toml", BuildOptions{false, scratch_dir()});
}

std::size_t lines_of(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace

TEST(ConfigEventDriven, SpheresAreCompressedAndRunOnTheTimeSchedule) {
  EventDrivenConfig config = build_text(kSpheres);
  ASSERT_TRUE(config.compression.has_value());
  EXPECT_DOUBLE_EQ(config.compression->target_packing_fraction, 0.35);
  EventDrivenSimulation& sim = *config.simulation;
  EXPECT_EQ(sim.size(), 200u);
  EXPECT_NEAR(sim.packing_fraction(), 0.25, 1e-12);  // inserted at 0.25, grown to 0.35
  sim.compress(*config.compression);
  EXPECT_NEAR(sim.packing_fraction(), 0.35, 1e-12);
  const double start = sim.time();
  const EventDrivenSample last = sim.run(config.schedule);
  EXPECT_NEAR(last.time, start + 2.0, 1e-9);
  EXPECT_GT(last.collisions, 100u);
  EXPECT_NEAR(last.temperature, 1.0, 1e-9);     // exact: collisions conserve energy
  EXPECT_GT(last.compressibility_factor, 3.0);  // CS at 0.35: 5.2
  EXPECT_LT(last.compressibility_factor, 8.0);
  EXPECT_EQ(lines_of(config.schedule.thermo_path), 1u + 4u);  // header + 2.0 / 0.5 rows
  EXPECT_GT(lines_of(config.schedule.rdf_path), 50u);
  EXPECT_TRUE(std::filesystem::exists(config.schedule.msd_fit_path));
  ASSERT_TRUE(sim.diffusion().has_value());
  EXPECT_GT(sim.diffusion()->diffusion, 0.0);
}

TEST(ConfigEventDriven, CubesStartOnTheLatticeAndMelt) {
  const std::string text = R"([event_driven]
shape = "cube"
count = 27
packing_fraction = 0.2
time = 1.0
sample_every = 0.25
)";
  EventDrivenConfig config = build_text(text);
  EXPECT_FALSE(config.compression.has_value());
  EventDrivenSimulation& sim = *config.simulation;
  ASSERT_TRUE(sim.has_cubes());
  EXPECT_NEAR(sim.packing_fraction(), 0.2, 1e-12);
  EXPECT_NEAR(sim.sample().cubatic_order, 1.0, 1e-9);  // aligned start
  const EventDrivenSample last = sim.run(config.schedule);
  EXPECT_GT(last.collisions, 10u);
  EXPECT_NEAR(last.temperature, 1.0, 1e-9);
  EXPECT_GT(last.rotational_temperature, 0.0);
  EXPECT_EQ(sim.cubes()->mass(), 1.0);
}

TEST(ConfigEventDriven, CubesTakeAMassOrADensity) {
  const std::string text = R"([event_driven]
shape = "cube"
count = 27
packing_fraction = 0.2
edge = 2.0
time = 1.0
)";
  EventDrivenConfig heavy = build_text(replace_first(text, "edge = 2.0", "edge = 2.0\nmass = 3.5"));
  EXPECT_EQ(heavy.simulation->cubes()->mass(), 3.5);
  EventDrivenConfig dense =
      build_text(replace_first(text, "edge = 2.0", "edge = 2.0\ndensity = 0.5"));
  EXPECT_DOUBLE_EQ(dense.simulation->cubes()->mass(), 0.5 * 8.0);
  EXPECT_NEAR(dense.simulation->sample().temperature, 1.0, 1e-12);
}

TEST(ConfigEventDriven, BinaryMixturesTakeTheParticleSizeKeysAndMassesFromADensity) {
  const std::string text = replace_first(kSpheres, "temperature = 1.0", R"(temperature = 1.0
radius_distribution = "bidisperse"
radius = 0.25
large_radius = 0.5
large_fraction = 0.4
density = 2.0)");
  EventDrivenConfig config = build_text(text);
  EventDrivenSimulation& sim = *config.simulation;
  sim.compress(*config.compression);
  EXPECT_NEAR(sim.packing_fraction(), 0.35, 1e-12);
  // Exactly 80 large spheres; every mass is 2 (4/3) pi r^3 at the grown radius.
  const System frame = sim.frame();
  const ParticleData& p = frame.particles;
  int large = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const bool big = std::abs(p.radius[i] - 0.5) < 1e-12;
    EXPECT_TRUE(big || std::abs(p.radius[i] - 0.25) < 1e-12) << p.radius[i];
    large += big ? 1 : 0;
    EXPECT_EQ(p.species[i], big ? 1 : 0);
    EXPECT_NEAR(p.mass[i], 2.0 * 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3), 1e-12);
  }
  EXPECT_EQ(large, 80);
  EXPECT_DOUBLE_EQ(config.schedule.rdf_length, 0.5);  // the small diameter
  EXPECT_EQ(frame.species[0].name, "small");
  EXPECT_EQ(frame.species[1].name, "large");
  const EventDrivenSample last = sim.run(config.schedule);
  EXPECT_GT(last.compressibility_factor, 1.5);
  EXPECT_NEAR(last.temperature, 1.0, 0.3);
  // The RDF file has the totals and every species pair.
  std::ifstream rdf(config.schedule.rdf_path);
  std::string header;
  std::getline(rdf, header);
  EXPECT_EQ(header,
            "r_over_length,g,n,g_small_small,g_small_large,g_large_large,n_small_small,"
            "n_small_large,n_large_small,n_large_large");
}

TEST(ConfigEventDriven, LognormalRadiiMayPackAboveTheMonodisperseMaximumInInput) {
  // 0.75 is refused for equal spheres but allowed to a polydisperse input (the engine's own
  // jamming check is what stops an impossible one); here only the build is checked.
  const std::string text =
      replace_first(replace_first(kSpheres, "temperature = 1.0",
                                  "temperature = 1.0\nradius_distribution = \"lognormal\"\n"
                                  "lognormal_sigma = 0.2"),
                    "packing_fraction = 0.35", "packing_fraction = 0.75");
  EventDrivenConfig config = build_text(text);
  EXPECT_DOUBLE_EQ(config.compression->target_packing_fraction, 0.75);
  double r_min = 1e9, r_max = 0;
  const System frame = config.simulation->frame();
  for (double r : frame.particles.radius) {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  EXPECT_GT(r_max / r_min, 1.5);
}

TEST(ConfigEventDriven, BadInputsNameTheKey) {
  auto expect_error = [](const std::string& text, const std::string& piece, const std::string& key,
                         const std::string& message) {
    const Error e = caught([&] { build_text(text); });
    EXPECT_EQ(e.where(), at_line(text, piece, key)) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  };
  expect_error(replace_first(kSpheres, "packing_fraction = 0.35", "packing_fraction = 0.8"),
               "packing_fraction = 0.8", "event_driven.packing_fraction",
               "above the densest packing of equal spheres");
  expect_error(replace_first(kSpheres, "packing_fraction = 0.35", "packing_fraction = 1.2"),
               "packing_fraction = 1.2", "event_driven.packing_fraction", "out of range");
  expect_error(
      replace_first(kSpheres, "temperature = 1.0", "temperature = 1.0\nmass = 2\ndensity = 1"),
      "density = 1", "event_driven.density", "not both");
  expect_error(replace_first(kSpheres, "temperature = 1.0", "temperature = 1.0\nlarge_radius = 1"),
               "large_radius = 1", "event_driven.large_radius",
               "radius_distribution = \"bidisperse\"");
  expect_error(replace_first(kSpheres, "shape = \"sphere\"", "shape = \"cube\"\nradius = 0.5"),
               "radius = 0.5", "event_driven.radius", "used only with shape = \"sphere\"");
  expect_error(replace_first(replace_first(kSpheres, "shape = \"sphere\"", "shape = \"cube\""),
                             "count = 200", "count = 200\nedge = 1.0"),
               "count = 200", "event_driven.count", "not a cube number");
  expect_error(replace_first(kSpheres, "sample_every = 0.5", "sample_every = 5.0"),
               "sample_every = 5.0", "event_driven.sample_every", "longer than the run");
  expect_error(replace_first(kSpheres, "fit_end = 2.0", ""), "fit_start",
               "event_driven.msd.fit_start", "give both");
  // Bounds on the work: each of these used to run for ever.
  expect_error(
      replace_first(kSpheres, "temperature = 1.0", "temperature = 1.0\ngrowth_rate = 1e12"),
      "growth_rate = 1e12", "event_driven.growth_rate", "times the thermal speed");
  expect_error(
      replace_first(kSpheres, "temperature = 1.0", "temperature = 1.0\ngrowth_rate = 1e-12"),
      "growth_rate = 1e-12", "event_driven.growth_rate", "cannot finish");
  const std::string dense_cubes =
      replace_first(replace_first(replace_first(kSpheres, "shape = \"sphere\"", "shape = \"cube\""),
                                  "count = 200", "count = 216"),
                    "packing_fraction = 0.35", "packing_fraction = 0.995");
  expect_error(dense_cubes, "packing_fraction = 0.995", "event_driven.packing_fraction",
               "above 0.99");
}

// ---- bounds on the work (run_bounds.hpp) ----

TEST(ConfigEventDriven, TheCollisionEstimateMatchesTheRunWithinAFactorOfTwo) {
  // The estimate that refuses endless runs must be the right order: compare it with the
  // collisions the engines really make (spheres at 0.35 after growth, cubes melting at 0.3).
  EventDrivenConfig spheres = build_text(kSpheres);
  spheres.simulation->compress(*spheres.compression);
  const std::uint64_t before = spheres.simulation->spheres()->total_collisions();
  spheres.simulation->run(spheres.schedule);
  const auto made = static_cast<double>(spheres.simulation->spheres()->total_collisions() - before);
  EXPECT_GT(spheres.work.run_collisions, made / 2) << made;
  EXPECT_LT(spheres.work.run_collisions, made * 2) << made;
  EXPECT_GT(spheres.work.compression_collisions, 0.0);

  const std::string cubes_text = R"([event_driven]
shape = "cube"
count = 125
packing_fraction = 0.3
equilibrate = 0.5
time = 1.0
sample_every = 0.5
)";
  EventDrivenConfig cubes = build_text(cubes_text);
  cubes.simulation->run(cubes.schedule);
  const auto cube_made = static_cast<double>(cubes.simulation->cubes()->total_collisions());
  EXPECT_GT(cubes.work.equilibration_collisions + cubes.work.run_collisions, cube_made / 2)
      << cube_made;
  EXPECT_LT(cubes.work.equilibration_collisions + cubes.work.run_collisions, cube_made * 2)
      << cube_made;
  EXPECT_TRUE(spheres.warnings.empty());
  EXPECT_TRUE(cubes.warnings.empty());
}

TEST(ConfigEventDriven, ALongRunWarnsWithTheEstimateAndAnEndlessOneIsRefused) {
  // 200 spheres at 0.35 make ~14 collisions per sphere and unit time: t = 1e6 is ~1.4e9
  // collisions, about 2 h at the nominal cost (over kWarnAboveSeconds); t = 1e9 is months.
  const std::string long_run = replace_first(kSpheres, "time = 2.0", "time = 1e6");
  const EventDrivenConfig config = build_text(long_run);
  ASSERT_EQ(config.warnings.size(), 1u);
  EXPECT_NE(config.warnings[0].find(at_line(long_run, "time = 1e6", "event_driven.time")),
            std::string::npos)
      << config.warnings[0];
  EXPECT_NE(config.warnings[0].find("collisions"), std::string::npos) << config.warnings[0];
  EXPECT_GT(config.work.seconds(), kWarnAboveSeconds);

  const std::string endless = replace_first(kSpheres, "time = 2.0", "time = 1e9");
  const Error e = caught([&] { build_text(endless); });
  EXPECT_EQ(e.where(), at_line(endless, "time = 1e9", "event_driven.time"));
  EXPECT_NE(e.message().find("cannot finish"), std::string::npos) << e.what();
  // The time scales as 1/sqrt(kT): a hot run of the same length is refused as well.
  const std::string hot = replace_first(replace_first(kSpheres, "time = 2.0", "time = 1e3"),
                                        "temperature = 1.0", "temperature = 1e12");
  EXPECT_NE(caught([&] { build_text(hot); }).message().find("cannot finish"), std::string::npos);
}

TEST(ConfigEventDriven, ProgressCallbacksDoNotChangeTheRun) {
  // The compression and equilibration report progress between blocks of collisions; the
  // blocks cut the loop, not the events, so the run is bit for bit the one without them.
  const std::string text = replace_first(kSpheres, "time = 2.0", "equilibrate = 1.0\ntime = 2.0");
  EventDrivenConfig plain = build_text(text);
  plain.simulation->compress(*plain.compression);
  const EventDrivenSample a = plain.simulation->run(plain.schedule);

  EventDrivenConfig watched = build_text(text);
  CompressionParams params = *watched.compression;
  std::vector<double> growth, equilibration;
  params.progress = [&](double f) { growth.push_back(f); };
  watched.simulation->compress(params);
  const EventDrivenSample b =
      watched.simulation->run(watched.schedule, {}, [&](double f) { equilibration.push_back(f); });
  EXPECT_GT(growth.size(), 2u);
  EXPECT_GT(equilibration.size(), 2u);
  for (std::size_t k = 1; k < equilibration.size(); ++k)
    EXPECT_GE(equilibration[k], equilibration[k - 1]);
  EXPECT_EQ(equilibration.back(), 1.0);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.compressibility_factor, b.compressibility_factor);
  EXPECT_EQ(plain.simulation->unwrapped_centres(), watched.simulation->unwrapped_centres());
}
