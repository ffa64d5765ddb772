#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>

namespace mesopart::cli {

namespace {
std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "--";
  const auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}
}  // namespace

Progress::Progress(std::uint64_t total_steps, std::uint64_t first_step, std::uint64_t log_every,
                   bool quiet)
    : total_(total_steps),
      first_step_(first_step),
      every_(std::max<std::uint64_t>(1, log_every)),
      quiet_(quiet || log_every == 0),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress Progress::phase(std::string label, bool quiet) {
  Progress p(100, 0, 1, quiet);
  p.label_ = std::move(label);
  return p;
}

void Progress::update_fraction(double fraction) {
  const auto done = static_cast<std::uint64_t>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  if (any_ && done <= last_done_) return;
  any_ = true;
  last_done_ = done;
  update(done, 0.0);
}

std::string Progress::line(std::uint64_t done, double rate) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double steps_per_s = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = steps_per_s > 0 ? static_cast<double>(total_ - done) / steps_per_s : -1;
  const double pct = total_ > 0 ? 100.0 * static_cast<double>(done) / total_ : 100.0;
  if (!label_.empty())
    return fmt::format("{} ({:5.1f}%)  elapsed {}  ETA {}", label_, pct, format_duration(elapsed),
                       format_duration(eta));
  return fmt::format("step {} ({:5.1f}%)  {:.4g} steps/s  {:.3g} particle-steps/s  ETA {}",
                     first_step_ + done, pct, steps_per_s, rate, format_duration(eta));
}

void Progress::update(std::uint64_t done, double rate) {
  if (quiet_) return;
  if (tty_) {
    const auto now = std::chrono::steady_clock::now();
    if (done != total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    const int width = 30;
    const int filled =
        total_ > 0 ? static_cast<int>(width * static_cast<double>(done) / total_) : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    fmt::print(stderr, "\r[{}] {}   ", bar, line(done, rate));
    std::fflush(stderr);
    drawn_ = true;
  } else if (done % every_ == 0 || done == total_) {
    fmt::print(stderr, "{}\n", line(done, rate));
  }
}

void Progress::finish() {
  if (drawn_) fmt::print(stderr, "\n");
  drawn_ = false;
}

}  // namespace mesopart::cli
