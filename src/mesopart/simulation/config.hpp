// The TOML input file -> a ready-to-run Simulation, built through the same public API that
// tests use, plus what the CLI needs around the run (steps, outputs, checkpoint, minimisation,
// threads). Every key is validated (io/toml_schema); docs/input-reference.md lists them all.
// The library prints nothing: what happened is returned for the caller to report.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/integrators/fire.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

struct Frame;

struct BuildOptions {
  /// Resuming from a checkpoint: output files are appended to instead of truncated and no
  /// minimisation is planned (the CLI then loads the checkpoint into the simulation).
  bool resume = false;
  /// When non-empty, replaces [output] directory (the CLI's --output-dir, tests' temp dirs).
  std::string output_directory;
  /// The particles of [particles] source = "arrays": the Python API's NumPy arrays, as a Frame
  /// (its box is replaced by [box], which such an input must have).
  std::shared_ptr<const Frame> start_frame = nullptr;
};

/// Where and when checkpoints are written. `path` is resolved against the output directory
/// and may contain "{step}" (see CheckpointWriter::path_for).
struct CheckpointPlan {
  bool enabled = false;      ///< [output.checkpoint] was given
  std::string path;          ///< resolved path (template)
  std::uint64_t every = 0;   ///< periodic checkpoints (0 = none; the writer is an observer)
  bool write_final = false;  ///< one more at the end of the run
};

/// [minimize]: FIRE before the run, then velocities drawn again at the initial temperature.
struct MinimizePlan {
  bool enabled = false;
  FireOptions fire;
};

/// An analysis on a start/every schedule ([analysis.rdf] ...): it records at the steps
/// k >= start with k % every == 0.
struct AnalysisSchedule {
  std::string where;  ///< "file:line:analysis.rdf.start" (or the table, when start is absent)
  std::string table;  ///< "analysis.rdf"
  std::uint64_t start = 0, every = 1;
};

struct RunConfig {
  std::unique_ptr<Simulation> simulation;
  std::uint64_t steps = 0;  ///< [run] steps
  int threads = 0;          ///< [run] threads; 0 = the OpenMP default
  std::uint64_t progress_every = 1;
  std::string input_path;        ///< the file name as given (or the name of a string input)
  std::string output_directory;  ///< resolved; created by the builder
  CheckpointPlan checkpoint;
  MinimizePlan minimize;
  /// [particles] temperature: kT the velocities were drawn at, and whether they were drawn
  /// (a file source without temperature keeps the file's velocities).
  double initial_kT = 0.0;
  bool assigned_velocities = false;
  bool resume = false;
  /// Every analysis with a start/every schedule, for never_recorded_warnings.
  std::vector<AnalysisSchedule> analysis_schedules;
};

/// One warning for each analysis of `config` that records nothing in the steps first..last
/// (its first due step lies past the last step), naming the key and the values: such an
/// analysis writes no file, so the run would end silently without it.
std::vector<std::string> never_recorded_warnings(const RunConfig& config, std::uint64_t first,
                                                 std::uint64_t last);

/// Reads, validates and builds `path`. Throws Error (where = "file:line:key") on any problem.
RunConfig build_from_toml_file(const std::string& path, const BuildOptions& options = {});
/// The same from text; `name` stands for the file in messages, and its directory is the one
/// relative particle files are looked up in.
RunConfig build_from_toml_string(std::string_view text, std::string name,
                                 const BuildOptions& options = {});

/// What minimize_before_run did, for the caller to report.
struct MinimizeReport {
  FireResult fire;
  double initial_energy = 0.0;
  double initial_max_force = 0.0;
  /// One line: "FIRE: 123 steps, energy 10.5 -> -300.2, max force 1e5 -> 9.6e-5 (converged)".
  std::string summary;
};

/// Runs FIRE on config.simulation when config.minimize.enabled (Simulation::compute_forces
/// gives the forces and the potential energy), draws the velocities again at initial_kT if
/// they were drawn at build time (FIRE leaves them at zero), and sets the simulation up
/// again so its overlap checks see the minimised positions. Call it before run().
MinimizeReport minimize_before_run(RunConfig& config);

}  // namespace mesopart
