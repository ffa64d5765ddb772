// LAMMPS data files written from a System (what LAMMPS's write_data writes): the state as a
// start for LAMMPS's read_data, for ASE (`lammps-data`, atom_style atomic), MDAnalysis (`DATA`)
// and mesopart's own [particles] source = "file".
#pragma once
#include <ostream>
#include <string>

#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Writes the local particles in tag order: the header (atoms, atom types = the species count,
/// box bounds), then for atom_style "atomic" the Masses section (type t = species t - 1; every
/// particle of a species must have one mass, Error otherwise) and "Atoms # atomic" rows
/// `id type x y z ix iy iz`; for "sphere" "Atoms # sphere" rows
/// `id type diameter density x y z ix iy iz` (density = mass / (pi d^3 / 6), or the mass when
/// d = 0, LAMMPS's rule) and omega in the Velocities rows. Ids are tag + 1; positions wrapped;
/// every double in its shortest round-trip form. The species names follow the Masses rows and
/// the title as comments. Bounded axes are written as box bounds too (a data file has no
/// boundary flags: those are the LAMMPS input's `boundary`).
void write_lammps_data(std::ostream& out, const System& system, const std::string& atom_style,
                       const std::string& title);

}  // namespace mesopart
