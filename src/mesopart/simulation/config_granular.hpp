// The DEM part of the TOML builder (config.cpp): [granular] and [[granular.material]] (the
// contact law and the materials), [[wall]], [gravity], [[substrate]] (frozen sheets of fused
// spheres), and the DEM outputs [output.walls], [output.substrates], [output.contacts] and
// [analysis.granular]. Internal to simulation/; docs/input-reference.md lists every key.
#pragma once
#include <filesystem>
#include <memory>
#include <vector>

#include "mesopart/core/vec3.hpp"
#include "mesopart/interactions/interaction.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/observer_tables.hpp"

namespace mesopart {

class GranularPair;
class Walls;
class Simulation;

/// What the DEM sections built (owned by the Simulation once added).
struct GranularParts {
  GranularPair* pair = nullptr;
  Walls* walls = nullptr;
  Vec3 gravity;
  bool any() const { return pair != nullptr; }
};

/// [[substrate]]: frozen sheets, added before [particles] so random insertion avoids them.
void add_substrates(const TomlTable& root, System& system);

/// [granular] (+ materials), [[wall]], [gravity]: appends the interactions to `out`.
GranularParts read_granular(const TomlTable& root, const System& system,
                            std::vector<std::unique_ptr<Interaction>>& out);

// The readers of the granular rows of observer_tables: [output.walls], [output.substrates],
// [output.contacts] and [analysis.granular] (each refused without what it observes).
void read_walls_output(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_substrates_output(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_contacts_output(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_granular_stats(const TomlTable& t, const ObserverRow& row, ObserverContext& c);

}  // namespace mesopart
