// LAMMPS text dump ("dump custom" layout) of the local particles, readable by LAMMPS's
// read_dump/rerun, OVITO and VMD. LAMMPS ids must be >= 1 while mesopart tags start at 0, so
// the id column is tag + 1 and the type column is species index + 1.
#pragma once
#include <ostream>

#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Writes one frame: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS (pp on periodic axes, ff on bounded
/// ones) and "ATOMS id type x y z vx vy vz ix iy iz radius mass" rows with positions as stored
/// (wrapped) and doubles in their shortest round-trip form; with `omega` the angular velocity
/// follows as LAMMPS's "omegax omegay omegaz", and with rigid bodies each sphere's body
/// orientation as LAMMPS's "quatw quati quatj quatk" (identity for a free particle).
void write_lammps_dump_frame(std::ostream& out, const System& system, bool omega);
/// The same with omega written when the system has rigid bodies.
void write_lammps_dump_frame(std::ostream& out, const System& system);

}  // namespace mesopart
