// Chemical element symbols for the species column of extxyz trajectories. ASE (ase.io.read)
// turns that column into Atoms symbols and refuses anything that is not an element, so every
// species is written as an element symbol (Species::element, or one derived here) and the
// user's species name goes into a column of its own.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/particles/species.hpp"

namespace mesopart {

/// True for the symbols of the elements H (Z = 1) to Og (Z = 118), case as in the periodic
/// table ("Si", not "si" or "SI").
bool is_element_symbol(std::string_view symbol);

/// The element symbol of each species, by species index: Species::element when set; otherwise
/// the name itself when it is an element symbol; otherwise, species by species in index order,
/// the lightest element that no other species has (explicitly or by its name) and that no
/// earlier species was given (H, He, Li, ... past the symbols already taken). Beyond 118
/// symbols the sequence starts again at H. Deterministic: the same table gives the same symbols.
std::vector<std::string> species_elements(const SpeciesTable& species);

}  // namespace mesopart
