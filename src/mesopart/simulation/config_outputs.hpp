// [output] and [analysis] of the TOML builder: every writer and on-the-fly analysis a run
// schedules, added to the Simulation as observers. Internal to simulation/.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_granular.hpp"

namespace mesopart::config_detail {

struct Outputs {
  std::filesystem::path directory;
  CheckpointPlan checkpoint;
  std::uint64_t progress_every = 1;
};

/// `rotating`: the particles turn (granular spheres, rigid bodies), so trajectories carry omega.
Outputs read_output(const TomlTable& root, const BuildOptions& options, std::uint64_t steps,
                    const GranularParts& granular, bool rotating, Simulation& sim);

/// The start/every schedule of each analysis table present (defaults as their readers: start
/// 0, every 100), read again after the readers validated them.
std::vector<AnalysisSchedule> analysis_schedules(const TomlTable& analysis);

void read_analysis(const TomlTable& root, const std::filesystem::path& out_dir, bool append,
                   const GranularParts& granular, Simulation& sim);

}  // namespace mesopart::config_detail
