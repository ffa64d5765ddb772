// LAMMPS data files (read_data/write_data's format, also written by ASE and MDAnalysis) as a
// starting configuration: box, atoms, masses, velocities, and for atom_style sphere the
// diameters, densities and angular velocities. Atom styles atomic and sphere, and charge,
// molecular and full without charges or bonds (MDAnalysis writes molecular or full); topology
// (bonds, angles, ...), non-zero charges or a tilted box are refused, naming the line.
#pragma once
#include <string>

#include "mesopart/io/extxyz.hpp"
#include "mesopart/particles/species.hpp"

namespace mesopart {

/// Reads `path` into a Frame (the type the extxyz reader fills, so both go through
/// system_from_frame): type t becomes species[t - 1] (the order of [[species]], as the LAMMPS
/// dump writes `type = species index + 1`); ids become tags (id - 1); image flags, velocities,
/// and with atom_style sphere radius = diameter / 2, mass = density * pi d^3 / 6 (density itself
/// when d = 0, LAMMPS's rule) and omega from the Velocities section. Masses come from the
/// Masses section (not sphere), else the species' own. The style is `atom_style` when not empty,
/// else the "Atoms # style" hint, else the column count (5 or 8: atomic, 7 or 10: sphere; 6 or
/// 9 are refused as ambiguous). Every error is an Error whose where() is "<file>:<line>".
Frame read_lammps_data(const std::string& path, const SpeciesTable& species,
                       const std::string& atom_style = "");
/// One of the styles read_lammps_data reads.
bool is_lammps_atom_style(const std::string& name);

}  // namespace mesopart
