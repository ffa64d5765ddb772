// [[species]], [box] and [particles] of the TOML builder (config.cpp builds the rest), and the
// species helpers its other parts share. Internal to simulation/.
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/particles/species.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {
struct Frame;
}

namespace mesopart::config_detail {

/// [box]: the box when its lengths (or lo and hi) were given, and the periodic axes.
struct BoxSpec {
  std::optional<Box> box;  ///< when lengths or lo/hi were given
  std::array<bool, 3> periodic{true, true, true};
  bool periodic_given = false;  ///< [box] periodic was given (it then overrides a file's pbc)
};

SpeciesTable read_species(const TomlTable& root);
BoxSpec read_box(const TomlTable& root);

/// Fills system.particles (and, from a file or arrays, system.box); returns the temperature to
/// draw velocities at, if any. `arrays`: the Frame of source = "arrays" (the Python API), or
/// null.
std::optional<double> read_particles(const TomlTable& root, const BoxSpec& box,
                                     const std::filesystem::path& input_dir, System& system,
                                     const Frame* arrays, bool assign_velocities = true);

/// 'a', 'b', 'c': names for messages.
std::string quoted(const std::vector<std::string>& names);
std::vector<std::string> species_names(const SpeciesTable& species);
/// Index of species `name` read from `key` of `t`, with an error that lists the species.
int species_index(const TomlTable& t, std::string_view key, const std::string& name,
                  const SpeciesTable& species);

}  // namespace mesopart::config_detail
