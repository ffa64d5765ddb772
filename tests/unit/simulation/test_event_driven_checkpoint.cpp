// Checkpoint and resume of event-driven runs (EventDrivenSimulation): a run split at a
// checkpoint — even one that went on past it before "crashing" — and resumed writes the same
// thermo, trajectory, RDF, MSD and MSD-fit files and the same final checkpoint, byte for byte, as
// the run that never stopped; the [event_driven.checkpoint] keys; and the refusals (a step-based
// checkpoint and vice versa, the other shape, another count, a corrupt file, a checkpoint past
// the end of the run).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/event_driven_simulation.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& sub) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(::testing::TempDir()) / (std::string("mesopart_evckpt_") + info->name()) / sub;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  EXPECT_TRUE(in) << p;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

System spheres(std::size_t n, double phi, std::uint64_t seed) {
  System s;
  s.species.add({"sphere", 1.0, 0.5});
  const RadiusDistribution radii = RadiusDistribution::mono(0.5);
  s.box = Box::cube(box_length_for_packing_fraction(n, radii.mean_radius_cubed(), phi));
  insert_random(s, n, radii, 0, ParticleMass::fixed(1.0), seed);
  assign_maxwell_boltzmann(s.particles, 1.0, seed, 3);
  return s;
}

constexpr double kSampleEvery = 0.05;

/// `samples` samples of the spheres' schedule, every output on, files in `dir`.
EventDrivenSchedule schedule(const fs::path& dir, std::uint64_t samples) {
  EventDrivenSchedule s;
  s.equilibrate = 0.3;
  s.sample_every = kSampleEvery;
  s.duration = static_cast<double>(samples) * kSampleEvery;
  s.rdf_every = 2;
  s.rdf_r_max = 2.0;
  s.rdf_bins = 40;
  s.msd_every = 1;
  s.msd_fit = std::pair{0.1, 0.8};
  s.trajectory_every = 3;
  s.thermo_path = (dir / "thermo.csv").string();
  s.trajectory_path = (dir / "traj.xyz").string();
  s.rdf_path = (dir / "rdf.csv").string();
  s.msd_path = (dir / "msd.csv").string();
  s.msd_fit_path = (dir / "msd_fit.csv").string();
  s.checkpoint_path = (dir / "ckpt_{sample}.bin").string();
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no Error";
}

const char* const kFiles[] = {"thermo.csv", "traj.xyz", "rdf.csv", "msd.csv", "msd_fit.csv"};

}  // namespace

TEST(EventDrivenCheckpoint, SplitRunResumesByteForByte) {
  constexpr std::uint64_t kHalf = 10, kTotal = 20;
  const System start = spheres(64, 0.3, 9);

  // The run that never stops: no checkpoint on the way, a final one.
  const fs::path a = scratch("straight");
  {
    EventDrivenSimulation sim(start);
    EventDrivenSchedule s = schedule(a, kTotal);
    s.checkpoint_final = true;
    sim.run(s);
    ASSERT_EQ(sim.checkpoints_written().size(), 1u);
    EXPECT_EQ(sim.checkpoints_written()[0], (a / "ckpt_20.bin").string());
  }
  // A run that writes a checkpoint at kHalf, goes on 3 samples and "crashes" there.
  const fs::path b = scratch("split");
  {
    EventDrivenSimulation sim(start);
    EventDrivenSchedule s = schedule(b, kHalf + 3);
    s.checkpoint_every = kHalf;
    sim.run(s);
    ASSERT_EQ(sim.checkpoints_written().size(), 1u);
  }
  ASSERT_NE(slurp(a / "thermo.csv"), slurp(b / "thermo.csv"));
  // The resume: a fresh simulation from the same start, the checkpoint at kHalf.
  {
    EventDrivenSimulation sim(start);
    sim.load_checkpoint((b / "ckpt_10.bin").string());
    ASSERT_EQ(sim.resumed_sample(), std::optional<std::uint64_t>(kHalf));
    EXPECT_DOUBLE_EQ(sim.time(), 0.3 + kHalf * kSampleEvery);
    EventDrivenSchedule s = schedule(b, kTotal);
    s.checkpoint_final = true;
    sim.run(s);
    EXPECT_FALSE(sim.resumed_sample().has_value());
    ASSERT_TRUE(sim.diffusion().has_value());
  }
  for (const char* f : kFiles) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs";
  EXPECT_EQ(slurp(a / "ckpt_20.bin"), slurp(b / "ckpt_20.bin"));
  // 1 header + 20 rows.
  const std::string thermo = slurp(b / "thermo.csv");
  EXPECT_EQ(std::count(thermo.begin(), thermo.end(), '\n'), 21);

  // A checkpoint at the end resumes to nothing more; one past the end is refused.
  {
    EventDrivenSimulation sim(start);
    sim.load_checkpoint((a / "ckpt_20.bin").string());
    sim.run(schedule(a, kTotal));
    EXPECT_EQ(slurp(a / "thermo.csv"), thermo);
  }
  EventDrivenSimulation sim(start);
  sim.load_checkpoint((a / "ckpt_20.bin").string());
  const std::string past = error_of([&] { sim.run(schedule(a, kHalf)); });
  EXPECT_NE(past.find("past the end of the run (10 samples)"), std::string::npos) << past;
}

// The stop check (SIGINT/SIGTERM in the CLI) ends the run after a sample with a checkpoint of
// it and every file written up to it; resuming from that checkpoint gives the straight run.
TEST(EventDrivenCheckpoint, StoppedRunCheckpointsWhereItStoppedAndResumes) {
  const System start = spheres(64, 0.3, 9);
  const fs::path a = scratch("straight"), b = scratch("stopped");
  {
    EventDrivenSimulation sim(start);
    sim.run(schedule(a, 12));
    EXPECT_FALSE(sim.stopped_at().has_value());
  }
  {
    EventDrivenSimulation sim(start);
    std::uint64_t polls = 0;
    sim.set_stop_check([&] { return ++polls == 7; });
    sim.run(schedule(b, 12));
    EXPECT_EQ(sim.stopped_at(), std::optional<std::uint64_t>(7));
    ASSERT_EQ(sim.checkpoints_written().size(), 1u);
    EXPECT_EQ(sim.checkpoints_written()[0], (b / "ckpt_7.bin").string());
  }
  const std::string thermo = slurp(b / "thermo.csv");
  EXPECT_EQ(std::count(thermo.begin(), thermo.end(), '\n'), 8);  // header + 7 rows
  EXPECT_EQ(slurp(a / "thermo.csv").substr(0, thermo.size()), thermo);
  EXPECT_TRUE(fs::exists(b / "rdf.csv"));  // the analyses as at an end
  {
    EventDrivenSimulation sim(start);
    sim.load_checkpoint((b / "ckpt_7.bin").string());
    sim.run(schedule(b, 12));
  }
  for (const char* f : kFiles) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs";
}

TEST(EventDrivenCheckpoint, CubesSplitRunResumesByteForByte) {
  LatticeStartParams p;
  p.bodies_per_axis = 3;
  p.packing_fraction = 0.3;
  p.seed = 4;
  auto make = [&] { return EventDrivenSimulation(HardPolyhedronMD::cube_lattice(1.0, p), 1.0); };
  const fs::path a = scratch("straight"), b = scratch("split");
  {
    EventDrivenSimulation sim = make();
    sim.run(schedule(a, 12));
  }
  {
    EventDrivenSimulation sim = make();
    EventDrivenSchedule s = schedule(b, 6);
    s.checkpoint_final = true;
    sim.run(s);
  }
  {
    EventDrivenSimulation sim = make();
    sim.load_checkpoint((b / "ckpt_6.bin").string());
    sim.run(schedule(b, 12));
  }
  for (const char* f : kFiles) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs";
}

TEST(EventDrivenCheckpoint, ForeignMismatchedAndCorruptCheckpointsAreRefused) {
  const fs::path dir = scratch("refusals");
  const System start = spheres(64, 0.3, 9);
  {
    EventDrivenSimulation sim(start);
    EventDrivenSchedule s = schedule(dir, 4);
    s.checkpoint_final = true;
    sim.run(s);
  }
  const std::string ckpt = (dir / "ckpt_4.bin").string();

  // Another count: the error names the file and the counts.
  EventDrivenSimulation fewer(spheres(60, 0.3, 9));
  const std::string count = error_of([&] { fewer.load_checkpoint(ckpt); });
  EXPECT_NE(count.find(ckpt), std::string::npos) << count;
  EXPECT_NE(count.find("holds 64 spheres, the input 60"), std::string::npos) << count;
  EXPECT_FALSE(fewer.resumed_sample().has_value());

  // Cubes given a sphere checkpoint.
  LatticeStartParams p;
  p.bodies_per_axis = 4;
  EventDrivenSimulation cubes(HardPolyhedronMD::cube_lattice(1.0, p), 1.0);
  const std::string shape = error_of([&] { cubes.load_checkpoint(ckpt); });
  EXPECT_NE(shape.find("holds hard spheres, the input describes hard cubes"), std::string::npos)
      << shape;

  // A step-based checkpoint given to an event-driven input, and the other way round.
  Simulation step_based(start);
  const std::string step_path = (dir / "step.bin").string();
  write_checkpoint(step_path, step_based.save_state());
  EventDrivenSimulation sim(start);
  const std::string foreign = error_of([&] { sim.load_checkpoint(step_path); });
  EXPECT_NE(foreign.find("step-based run"), std::string::npos) << foreign;
  const std::string reverse = error_of([&] { step_based.load_state(read_checkpoint(ckpt)); });
  EXPECT_NE(reverse.find("event-driven run"), std::string::npos) << reverse;

  // Other schedule settings.
  sim.load_checkpoint(ckpt);
  EventDrivenSchedule other = schedule(dir, 8);
  other.rdf_every = 3;
  const std::string settings = error_of([&] { sim.run(other); });
  EXPECT_NE(settings.find("rdf settings"), std::string::npos) << settings;

  // A flipped byte: the container's checksum refuses it.
  std::string bytes = slurp(ckpt);
  bytes[bytes.size() / 2] ^= 0x20;
  const std::string corrupt_path = (dir / "corrupt.bin").string();
  std::ofstream(corrupt_path, std::ios::binary) << bytes;
  const std::string corrupt = error_of([&] { sim.load_checkpoint(corrupt_path); });
  EXPECT_NE(corrupt.find("checksum"), std::string::npos) << corrupt;
}

TEST(EventDrivenCheckpoint, CheckpointTableIsRead) {
  const fs::path dir = scratch("config");
  const std::string input = R"([system]
seed = 3
[event_driven]
shape = "sphere"
count = 64
packing_fraction = 0.2
time = 1.0
sample_every = 0.1
[event_driven.checkpoint]
file = "hs_{sample}.ckpt"
every = 4
)";
  BuildOptions options;
  options.output_directory = dir.string();
  const EventDrivenConfig c = build_event_driven_from_toml_string(input, "in.toml", options);
  EXPECT_EQ(c.schedule.checkpoint_every, 4u);
  EXPECT_TRUE(c.schedule.checkpoint_final);
  EXPECT_EQ(c.schedule.checkpoint_path, (dir / "hs_{sample}.ckpt").string());
  EXPECT_EQ(EventDrivenSimulation::checkpoint_path_for(c.schedule.checkpoint_path, 8),
            (dir / "hs_8.ckpt").string());
  const EventDrivenConfig none = build_event_driven_from_toml_string(
      input.substr(0, input.find("[event_driven.checkpoint]")), "in.toml", options);
  EXPECT_TRUE(none.schedule.checkpoint_path.empty());
  EXPECT_THROW(build_event_driven_from_toml_string(input + "often = true\n", "in.toml", options),
               Error);
}
