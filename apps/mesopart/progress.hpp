// Progress reporting for long runs: on a terminal a live bar (percent, steps/s, ETA) redrawn in
// place; in a log (stderr not a terminal) plain lines every `every` steps; every = 0: none.
// A phase (an event-driven compression or equilibration) counts percent instead of steps and
// names itself in each line.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace mesopart::cli {

class Progress {
 public:
  Progress(std::uint64_t total_steps, std::uint64_t first_step, std::uint64_t log_every,
           bool quiet);
  /// A phase of 100 percent: update(k) with k in 0..100, a line "<label> (k%) ... ETA" at each
  /// percent in a log (the rate of the event-driven sample lines, one per 1% of a run).
  static Progress phase(std::string label, bool quiet);
  /// For a phase: update(percent reached) when `fraction` (0..1) passes a new percent.
  void update_fraction(double fraction);
  void update(std::uint64_t done, double particle_steps_per_second);
  void finish();

 private:
  std::string line(std::uint64_t done, double particle_steps_per_second) const;
  std::uint64_t total_, first_step_, every_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
  std::string label_;  ///< a phase's name; empty for steps
  std::uint64_t last_done_ = 0;
  bool any_ = false;
};

}  // namespace mesopart::cli
