// Progress reporting for long runs: on a terminal a live bar (percent, steps/s, ETA) redrawn in
// place; in a log (stderr not a terminal) plain lines every `every` steps.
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
  void update(std::uint64_t done, double particle_steps_per_second);
  void finish();

 private:
  std::string line(std::uint64_t done, double particle_steps_per_second) const;
  std::uint64_t total_, first_step_, every_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace mesopart::cli
