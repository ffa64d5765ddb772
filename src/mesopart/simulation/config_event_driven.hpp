// The TOML input of an event-driven hard-body run ([event_driven], beside [system] and
// [output]) -> a ready EventDrivenSimulation and its time schedule. `mesopart run` takes this
// path when the input has an [event_driven] table; docs/input-reference.md lists the keys.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/event_driven_simulation.hpp"
#include "mesopart/simulation/run_bounds.hpp"

namespace mesopart {

struct EventDrivenConfig {
  std::unique_ptr<EventDrivenSimulation> simulation;
  EventDrivenSchedule schedule;
  /// Hard spheres started below their packing fraction: the Lubachevsky-Stillinger growth to
  /// run before the schedule.
  std::optional<CompressionParams> compression;
  std::string shape;  ///< "sphere" or "cube"
  std::string output_directory;
  /// The estimated collisions of compression, equilibration and run (run_bounds.hpp), and the
  /// warning when they take long (empty otherwise); the builder refuses what cannot finish.
  EventWork work;
  std::vector<std::string> warnings;
};

/// True when the input file has an [event_driven] table (Error for an unreadable file).
bool is_event_driven_input(const std::string& path);

EventDrivenConfig build_event_driven_from_toml_file(const std::string& path,
                                                    const BuildOptions& options = {});
EventDrivenConfig build_event_driven_from_toml_string(std::string_view text, std::string name,
                                                      const BuildOptions& options = {});

}  // namespace mesopart
