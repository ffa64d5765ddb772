// DL_POLY files written from a System: CONFIG/REVCON (the state, DL_POLY's start and restart
// configuration) and a HISTORY trajectory, for users who go on in DL_POLY or read the run with
// DL_POLY's tools, ASE (`dlp4`, `dlp-history`) or MDAnalysis (`CONFIG`, `HISTORY`).
// DL_POLY's cell is centred on the origin: positions are written as x - box centre, so
// read_dlpoly_config gives back the same configuration, shifted by that centre.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "mesopart/particles/system.hpp"

namespace mesopart {

/// DL_POLY's cell key for `box`: 2 (orthorhombic) when periodic on every axis, 6 (a slab:
/// x and y periodic, z not) and 0 (no periodic axis); any other mix has no DL_POLY cell and
/// throws an Error that says so.
int dlpoly_imcon(const Box& box);

/// What a written file calls each species: its element symbol (what ASE requires, and what
/// read_dlpoly_config maps back to the species of that element) or its name; either must fit
/// DL_POLY's 8 characters (Error otherwise).
struct DlpolyNames {
  std::vector<std::string> per_species;
};
DlpolyNames dlpoly_names(const System& system, bool species_names);

/// One CONFIG/REVCON: title, "levcfg imcon natoms", the cell (imcon > 0), then per particle in
/// tag order "name index" (index = tag + 1, the name in DL_POLY's a8 field), the position and,
/// with levcfg >= 1, the velocity and, with levcfg 2, the force; every double in its shortest
/// round-trip form.
void write_dlpoly_config(std::ostream& out, const System& system, const DlpolyNames& names,
                         int levcfg, const std::string& title);

/// HISTORY in DL_POLY Classic's layout (title, then "keytrj imcon natoms"), which grows by
/// appending frames (DL_POLY 4's header counts frames and would be rewritten at each one).
void write_dlpoly_history_header(std::ostream& out, const System& system, int keytrj,
                                 const std::string& title);
/// One frame: "timestep nstep natoms keytrj imcon dt time", the cell (imcon > 0), then per
/// particle in tag order "name index mass charge" (charge 0) and the records of keytrj.
void write_dlpoly_history_frame(std::ostream& out, const System& system, const DlpolyNames& names,
                                int keytrj);

}  // namespace mesopart
