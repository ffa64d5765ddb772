// The rigid-body part of the TOML builder's [analysis] table: [analysis.body_rdf],
// [analysis.body_msd], [analysis.order] and [analysis.fibre_network] build the observers of
// body_observers.hpp and fibre_observers.hpp: the readers of the body rows of observer_tables.
// Kept apart from config.cpp so the body analyses are read in one place.
#pragma once
#include <filesystem>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/observer_tables.hpp"

namespace mesopart {

class Simulation;

/// The readers of the body rows (each refuses its table, at its first key, without bodies).
void read_body_rdf(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_body_msd(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_order(const TomlTable& t, const ObserverRow& row, ObserverContext& c);
void read_fibre_network(const TomlTable& t, const ObserverRow& row, ObserverContext& c);

/// Reads the body tables (the rows of the family "bodies") from the [analysis] table `analysis`
/// and adds their observers to `sim` (whose System must already hold its bodies). Relative file
/// names are taken in `out_dir`; `append` (a resumed run) appends to the order time series.
void read_body_analysis(const TomlTable& analysis, const std::filesystem::path& out_dir,
                        bool append, Simulation& sim);

}  // namespace mesopart
