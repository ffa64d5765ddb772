// [output] and [analysis] of the TOML builder: every writer and on-the-fly analysis a run
// schedules, added to the Simulation as observers, from the rows of observer_tables; and the
// readers of the general rows ([output.thermo], ..., [analysis.rdf], [analysis.msd]). Internal
// to simulation/.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_granular.hpp"
#include "mesopart/simulation/observer_tables.hpp"

namespace mesopart::config_detail {

struct Outputs {
  std::filesystem::path directory;
  CheckpointPlan checkpoint;
  std::uint64_t progress_every = 1;
};

/// `rotating`: the particles turn (granular spheres, rigid bodies), so trajectories carry omega.
Outputs read_output(const TomlTable& root, const BuildOptions& options, std::uint64_t steps,
                    const GranularParts& granular, bool rotating, Simulation& sim);

/// The start/every schedule of each analysis table present (defaults from the rows), read
/// again after the readers validated them.
std::vector<AnalysisSchedule> analysis_schedules(const TomlTable& analysis);

void read_analysis(const TomlTable& root, const std::filesystem::path& out_dir, bool append,
                   const GranularParts& granular, Simulation& sim);

// The readers of the rows of observer_tables (the family "particles").
void read_thermo(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_trajectory(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_vtk(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_checkpoint(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_progress(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_rdf(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_msd(const TomlTable& t, const ObserverRow& row, ObserverContext& c);

}  // namespace mesopart::config_detail
