// What each libFuzzer target does with one input, in functions of their own so the regression
// test (tests/unit/fuzz) replays every input that once failed through exactly the same path.
// mesopart::Error is the correct answer to bad input and is swallowed here; anything else
// escaping, a crash, a hang or a sanitizer report is a finding.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/run_bounds.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart::fuzz {

/// A fresh directory for this process's files (readers that take a path get a file there;
/// builders write their probe files there), removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                    ("mesopart-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

inline BuildOptions scratch_options(bool resume) {
  BuildOptions options;
  options.resume = resume;
  options.output_directory = (scratch_dir() / "out").string();
  return options;
}

// A valid input may ask for millions of particles; building and setting those up is slow by
// design, not a bug, and would read as a hang (under the sanitizers a few thousand particles
// already take seconds). Inputs with a larger `count` anywhere are left out, and so is a
// built system of more than kMaxParticles (a substrate sheet or bodies of many spheres ask
// for them without a `count`) before it is set up.
inline constexpr std::int64_t kMaxCount = 1000;
inline constexpr std::size_t kMaxParticles = 5000;
// The builders refuse what would not fit in memory; scripts/fuzz stops a target at 2048 MB of
// RSS, and the sanitizers about double what the arrays take, so the builders are told less.
inline constexpr double kMemoryBudgetBytes = 400e6;

inline bool asks_for_too_many(const toml::node& node) {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [key, value] : *t) {
      if (key.str() == "count")
        if (const auto* n = value.as_integer(); n && n->get() > kMaxCount) return true;
      if (asks_for_too_many(value)) return true;
    }
  } else if (const toml::array* a = node.as_array()) {
    for (const toml::node& value : *a)
      if (asks_for_too_many(value)) return true;
  }
  return false;
}

/// fuzz_config: TOML text -> a configured, set-up simulation (no steps), through the entry
/// points of `mesopart run`: build_from_toml_string, or build_event_driven_from_toml_string
/// when the input has an [event_driven] table. False when the input was left out.
inline bool config_input(std::string_view text) {
  // Relative particle files are looked up beside the input: in the scratch directory.
  const std::string name = (scratch_dir() / "input.toml").string();
  cap_available_memory(kMemoryBudgetBytes);
  try {
    const TomlDocument doc = TomlDocument::from_string(text, name);
    if (asks_for_too_many(toml::parse(text))) return false;
    if (doc.root().table("event_driven").present()) {
      const EventDrivenConfig config =
          build_event_driven_from_toml_string(text, name, scratch_options(false));
    } else {
      const RunConfig config = build_from_toml_string(text, name, scratch_options(false));
      if (config.simulation->system().particles.n_local() > kMaxParticles) return false;
      config.simulation->setup();
    }
  } catch (const Error&) {
  }
  return true;
}

/// fuzz_extxyz: bytes -> extxyz frames -> Systems, as [particles] source = "file" reads them:
/// ExtxyzReader (which takes a path, so the bytes go to a scratch file) frame by frame, then
/// system_from_frame on each.
inline void extxyz_input(const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratch_dir() / "input.xyz").string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    ExtxyzReader reader(path);
    Frame frame;
    while (reader.next(frame)) {
      SpeciesTable species;
      const System system = system_from_frame(frame, species);
    }
  } catch (const Error&) {
  }
}

/// The inputs in tests/fuzz/inputs that wrote the checkpoint seeds (scripts/fuzz runs them).
inline constexpr const char* kCheckpointStepInputs[] = {"soft_spheres.toml", "dpd.toml",
                                                        "pour.toml", "rods.toml"};
inline constexpr const char* kCheckpointEventDrivenInput = "hard_spheres.toml";

/// The step-based simulations checkpoints are loaded into, built once (building them costs far
/// more than a load), each with the state it was built with, which is loaded back before every
/// input so one input's partial load cannot leak into the next.
struct CheckpointTargets {
  struct Step {
    RunConfig config;
    std::vector<unsigned char> pristine;
  };
  std::vector<Step> step;

  explicit CheckpointTargets(const std::filesystem::path& inputs_dir) {
    for (const char* name : kCheckpointStepInputs) {
      RunConfig config =
          build_from_toml_file((inputs_dir / name).string(), scratch_options(true));
      std::vector<unsigned char> pristine = config.simulation->save_state();
      step.push_back({std::move(config), std::move(pristine)});
    }
  }
};

/// Loads `payload` as `mesopart run --resume` does into each simulation, and sets up a
/// step-based one that loaded.
inline void load_everywhere(const std::vector<unsigned char>& payload,
                            const std::filesystem::path& inputs_dir) {
  static CheckpointTargets targets(inputs_dir);
  for (CheckpointTargets::Step& s : targets.step) {
    try {
      // The state comes back whole; the output-length record, read last, may refuse because
      // an earlier input's setup already wrote to the outputs (nothing this harness reads).
      s.config.simulation->load_state(s.pristine);
    } catch (const Error&) {
    }
    try {
      s.config.simulation->load_state(payload);
      s.config.simulation->setup();
    } catch (const Error&) {
    }
  }
  // The event-driven engine has no save_state (run() writes its checkpoints): built afresh.
  EventDrivenConfig event_driven = build_event_driven_from_toml_file(
      (inputs_dir / kCheckpointEventDrivenInput).string(), scratch_options(true));
  try {
    event_driven.simulation->load_state(payload, "fuzz.ckpt");
  } catch (const Error&) {
  }
}

/// fuzz_checkpoint: bytes -> decode_checkpoint (the file container: magic, version, size,
/// checksum) -> load_everywhere. A mutated payload almost never keeps its checksum, so the
/// bytes after the header are loaded directly too: that is what reaches the payload readers
/// (system_state and every component's load_state).
inline void checkpoint_input(const std::uint8_t* data, std::size_t size,
                             const std::filesystem::path& inputs_dir) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    load_everywhere(decode_checkpoint(bytes, "fuzz.ckpt"), inputs_dir);
  } catch (const Error&) {
  }
  if (size >= kCheckpointHeaderSize)
    load_everywhere(std::vector<unsigned char>(data + kCheckpointHeaderSize, data + size),
                    inputs_dir);
}

}  // namespace mesopart::fuzz
