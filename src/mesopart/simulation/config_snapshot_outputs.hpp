// The [output] tables of files other programs start from: [output.dlpoly_config] (DL_POLY's
// CONFIG/REVCON) and [output.lammps_data] (LAMMPS's data file), and the DL_POLY options of
// [output.trajectory] format = "dlpoly_history".
#pragma once
#include <filesystem>

#include "mesopart/io/dlpoly_write.hpp"
#include "mesopart/io/toml_schema.hpp"

namespace mesopart {

class Simulation;

/// Reads both tables of `output` (when present) and adds their SnapshotWriters to `sim`.
/// `rotating`: the particles turn, so the LAMMPS data file defaults to atom_style sphere.
void read_snapshot_outputs(const TomlTable& output, const std::filesystem::path& dir,
                           bool rotating, Simulation& sim);

/// `names` ("element", the default, or "species") of a DL_POLY table, checked against the
/// system's species; errors name the table's key.
DlpolyNames read_dlpoly_names(const TomlTable& table, const System& system);

/// The box must have a DL_POLY cell (io/dlpoly_write's dlpoly_imcon); an error names `key`.
void check_dlpoly_cell(const TomlTable& table, const char* key, const System& system);

}  // namespace mesopart
