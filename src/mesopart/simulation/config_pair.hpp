// [[pair]]: one table -> one Interaction, from the style's row of the registry
// (interactions/registry) and the key rows of pair_keys: global values, [[pair.species_params]]
// mixed per pair, [[pair.coeff]] on top, DPD's chi. Internal to the TOML builder (config.cpp).
#pragma once
#include <memory>

#include "mesopart/interactions/interaction.hpp"
#include "mesopart/particles/species.hpp"

namespace mesopart {

class TomlTable;

std::unique_ptr<Interaction> read_pair(const TomlTable& t, const SpeciesTable& species);

}  // namespace mesopart
