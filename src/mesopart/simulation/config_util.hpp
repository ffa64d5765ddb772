// Small helpers shared by the parts of the TOML builder (config*.cpp): re-locating a library
// Error at the input line that caused it, resolving output file names against the output
// directory, and reading the sphere-size keys. Internal to simulation/.
#pragma once
#include <filesystem>
#include <string>

#include "mesopart/core/error.hpp"

namespace mesopart {
class TomlTable;
struct RadiusDistribution;
}  // namespace mesopart

namespace mesopart::config_detail {

/// The sphere-size keys of a table (radius_distribution = "mono" | "bidisperse" | "lognormal",
/// radius, large_radius, large_fraction, lognormal_sigma), shared by [particles] and
/// [event_driven]; `species_radius` is the radius when the table has none. Defined in
/// config_particles.cpp.
RadiusDistribution read_radius_distribution(const TomlTable& t, double species_radius);

/// Runs `f`; an Error it throws is re-located at `where` (its message and hint are kept), so a
/// failure deep in the library points at the input line that caused it.
template <class F>
auto located(const std::string& where, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw Error(e.message(), where, e.hint());
  }
}

/// `file` relative to the output directory (an absolute path is kept), normalised.
inline std::string output_path(const std::filesystem::path& dir, const std::string& file) {
  const std::filesystem::path p(file);
  return (p.is_absolute() ? p : dir / p).lexically_normal().string();
}

}  // namespace mesopart::config_detail
