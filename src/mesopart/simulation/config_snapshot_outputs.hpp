// The [output] tables of files other programs start from: [output.dlpoly_config] (DL_POLY's
// CONFIG/REVCON) and [output.lammps_data] (LAMMPS's data file), the readers of their rows
// (observer_tables), and the DL_POLY options of [output.trajectory] format = "dlpoly_history".
#pragma once
#include <cstdint>
#include <filesystem>

#include "mesopart/io/dlpoly_write.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/observer_tables.hpp"

namespace mesopart {

class Simulation;

/// [output.dlpoly_config] and [output.lammps_data]: add their SnapshotWriters. With
/// `c.rotating` (the particles turn) the LAMMPS data file defaults to atom_style sphere.
void read_dlpoly_config(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_lammps_data(const TomlTable& t, const ObserverRow& row, ObserverContext& c);

/// The names key `key` ("element", the row's default, or "species") of a DL_POLY table,
/// checked against the system's species; errors name the table's key.
DlpolyNames read_dlpoly_names(const TomlTable& table, const StyleKey& key, const System& system);

/// The levcfg key `key` of a DL_POLY table (what each atom's record holds), in the row's range.
std::int64_t read_levcfg(const TomlTable& table, const StyleKey& key);

/// The box must have a DL_POLY cell (io/dlpoly_write's dlpoly_imcon); an error names `key`.
void check_dlpoly_cell(const TomlTable& table, const char* key, const System& system);

}  // namespace mesopart
