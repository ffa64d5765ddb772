#include "mesopart/simulation/run_bounds.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/io/toml_schema.hpp"

namespace mesopart {

namespace {

/// The value in kB of the line "key: N kB" of a /proc file, in bytes; nullopt if absent.
std::optional<double> proc_kb(const char* path, std::string_view key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0 || line.size() <= key.size() ||
        line[key.size()] != ':')
      continue;
    std::istringstream fields(line.substr(key.size() + 1));
    double kb = 0;
    if (fields >> kb) return kb * 1024.0;
  }
  return std::nullopt;
}

/// The number in a one-number file (cgroup v2 memory.max, memory.current); nullopt if the
/// file is absent or says "max".
std::optional<double> file_number(const std::string& path) {
  std::ifstream in(path);
  double value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

/// What this process's cgroup may still charge: under cgroup v2 memory.max less
/// memory.current of the process's own group (/proc/self/cgroup "0::/path"); under v1 the
/// memory controller's limit less usage where a container sees its own group mounted;
/// nullopt without a limit.
std::optional<double> cgroup_left() {
  const auto left = [](const std::string& limit, const std::string& usage) {
    const std::optional<double> max = file_number(limit);
    return max ? std::optional<double>(std::max(0.0, *max - file_number(usage).value_or(0.0)))
               : std::nullopt;
  };
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    if (std::optional<double> v2 = left(dir + "/memory.max", dir + "/memory.current")) return v2;
  }
  return left("/sys/fs/cgroup/memory/memory.limit_in_bytes",
              "/sys/fs/cgroup/memory/memory.usage_in_bytes");
}

std::optional<double>& memory_cap() {
  static std::optional<double> cap;
  return cap;
}

void take_smaller(std::optional<double>& available, std::optional<double> other) {
  if (other) available = available ? std::min(*available, *other) : *other;
}

}  // namespace

std::optional<double> available_memory_bytes() {
  std::optional<double> available = proc_kb("/proc/meminfo", "MemAvailable");
  take_smaller(available, cgroup_left());
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const double mapped = proc_kb("/proc/self/status", "VmSize").value_or(0.0);
    take_smaller(available, std::max(0.0, static_cast<double>(limit.rlim_cur) - mapped));
  }
  take_smaller(available, memory_cap());
  return available;
}

void cap_available_memory(std::optional<double> bytes) {
  memory_cap() = bytes;
}

std::string format_bytes(double bytes) {
  static constexpr const char* kUnits[] = {"B", "kB", "MB", "GB", "TB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 4) {
    bytes /= 1000.0;
    ++unit;
  }
  return unit == 0 ? fmt::format("{:.0f} B", bytes) : fmt::format("{:.3g} {}", bytes, kUnits[unit]);
}

namespace memory_estimate {

double particles(double count) {
  // ParticleData: x, v, f, omega, torque; mass, radius; species, tag, image, body.
  constexpr double arrays = 5 * sizeof(Vec3) + 2 * sizeof(double) + sizeof(int) +
                            sizeof(std::int64_t) + sizeof(Image) + sizeof(std::int32_t);
  // Neighbour list (reference position, row offset) and cell grid (cell, order, rank).
  constexpr double bookkeeping = sizeof(Vec3) + sizeof(std::uint32_t) + 3 * sizeof(std::uint32_t);
  return count * (arrays + bookkeeping);
}

double neighbor_list(double count, double number_density, double list_radius) {
  // Half the neighbours within the list radius, one 32-bit index each.
  const double per_particle =
      0.5 * number_density * (4.0 / 3.0) * std::numbers::pi * std::pow(list_radius, 3);
  return count * per_particle * sizeof(std::uint32_t);
}

double bodies(double count, double members) {
  // BodyData: com, momentum, principal moments, force, torque; orientation, angular moment;
  // mass, type; per member: start, tag, offset, index; plus each member's particle.
  constexpr double per_body = 5 * sizeof(Vec3) + 2 * 4 * sizeof(double) + sizeof(double) +
                              sizeof(int) + sizeof(std::uint32_t);
  constexpr double per_member = sizeof(std::int64_t) + sizeof(Vec3) + sizeof(std::uint32_t);
  return count * (per_body + members * per_member) + memory_estimate::particles(count * members);
}

double hard_bodies(double count) {
  // The System copy (the particle arrays), the flight state (position, velocity, time,
  // radius, counter), the cell grid and about four 32-byte events per body in the queue.
  constexpr double flight = 2 * sizeof(Vec3) + 3 * sizeof(double);
  constexpr double queue = 4 * 32.0;
  return memory_estimate::particles(count) + count * (flight + queue);
}

}  // namespace memory_estimate

void require_memory(const TomlTable& t, std::string_view key, double count, double bytes,
                    std::string_view what) {
  const std::optional<double> available = available_memory_bytes();
  if (!available || bytes <= *available) return;
  t.fail(key,
         fmt::format("{} = {:.0f} needs at least {} for {}, but this process can allocate only "
                     "{} (MemAvailable in /proc/meminfo, the cgroup's memory.max, or the ulimit -v limit)",
                     t.key_path(key), count, format_bytes(bytes), what, format_bytes(*available)),
         fmt::format("use at most about {:.3g}, or run on a machine with more memory",
                     std::floor(count * *available / bytes)));
}

void require_indexable(const TomlTable& t, std::string_view key, double particles) {
  constexpr double limit = std::numeric_limits<std::uint32_t>::max();
  if (particles <= limit) return;
  t.fail(key, fmt::format("{} asks for {:.4g} particles; neighbour lists index particles with "
                          "32 bits, at most {:.0f}",
                          t.key_path(key), particles, limit));
}

double hard_sphere_z(double phi, double phi_max) {
  const double cs = (1.0 + phi + phi * phi - phi * phi * phi) / std::pow(1.0 - phi, 3);
  if (phi <= 0.494) return cs;
  const double crystal =
      phi < phi_max ? 1.0 + 3.0 / (1.0 - phi / phi_max) : std::numeric_limits<double>::infinity();
  return std::max(cs, crystal);
}

double hard_cube_z(double phi) {
  const double c = std::cbrt(phi);
  return 1.0 + 2.0 * c / (1.0 - c);
}

double cube_collisions_per_second(double phi) {
  constexpr double lo = 0.65, hi = 0.9, slowdown = 6.0;
  if (phi <= lo) return kCubeCollisionsPerSecond;
  const double f = std::min(1.0, (phi - lo) / (hi - lo));
  return kCubeCollisionsPerSecond / std::pow(slowdown, f);
}

double collision_rate_per_body(double z, double kT, double mass, double sigma) {
  return 6.0 * std::max(z - 1.0, 0.0) * std::sqrt(kT / (std::numbers::pi * mass)) / sigma;
}

std::string format_duration_long(double seconds) {
  if (!(seconds >= 0)) return "--";
  if (seconds >= 365.25 * 86400.0) return fmt::format("{:.2g} years", seconds / (365.25 * 86400));
  if (seconds >= 2 * 86400.0) return fmt::format("{:.0f} days", seconds / 86400.0);
  const auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

std::string EventWork::describe() const {
  return fmt::format(
      "{:.2g} collisions (compression {:.2g}, equilibration {:.2g}, recorded run {:.2g}), "
      "about {} at {:.2g} collisions/s",
      total(), compression_collisions, equilibration_collisions, run_collisions,
      format_duration_long(seconds()), collisions_per_second);
}

std::string check_event_work(const TomlTable& t, std::string_view key, const EventWork& work,
                             const std::string& hint) {
  const double seconds = work.seconds();
  if (!(seconds <= kRefuseAboveSeconds))
    t.fail(key,
           fmt::format("this run cannot finish: it needs an estimated {} (more than the {} "
                       "mesopart accepts)",
                       work.describe(), format_duration_long(kRefuseAboveSeconds)),
           hint);
  if (seconds > kWarnAboveSeconds)
    return fmt::format("{}: this run needs an estimated {}; {}", t.where(key), work.describe(),
                       hint);
  return {};
}

}  // namespace mesopart
