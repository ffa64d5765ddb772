#include "mesopart/simulation/config_snapshot_outputs.hpp"

#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/lammps_data_write.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/observers/snapshot_writer.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

DlpolyNames read_dlpoly_names(const TomlTable& table, const StyleKey& key, const System& system) {
  const std::string names = read_choice(table, key, {"element", "species"});
  try {
    return dlpoly_names(system, names == "species");
  } catch (const Error& e) {
    table.fail(key.name, e.message(), e.hint());
  }
}

std::int64_t read_levcfg(const TomlTable& table, const StyleKey& key) {
  // Read unchecked and checked here, for a message that says what each level holds.
  const auto levcfg =
      table.optional<std::int64_t>(key.name, static_cast<std::int64_t>(*key.fallback));
  if (!key.range.contains(static_cast<double>(levcfg)))
    table.fail(key.name, fmt::format("levcfg = {}: 0 (positions), 1 (and velocities) or 2 "
                                     "(and forces)",
                                     levcfg));
  return levcfg;
}

void check_dlpoly_cell(const TomlTable& table, const char* key, const System& system) {
  try {
    dlpoly_imcon(system.box);
  } catch (const Error& e) {
    table.fail(key, e.message(), e.hint());
  }
}

namespace {

std::string title(const System& system, const char* what) {
  return fmt::format("mesopart {}, step {}, time {}", what, system.step, system.time);
}

}  // namespace

void read_dlpoly_config(const TomlTable& config, const ObserverRow& row, ObserverContext& c) {
  const System& system = c.sim.system();
  const std::string file = read_key<std::string>(config, row.key("file"));
  const auto every = read_key<std::uint64_t>(config, row.key("every"));
  const std::int64_t levcfg = read_levcfg(config, row.key("levcfg"));
  DlpolyNames names = read_dlpoly_names(config, row.key("names"), system);
  check_dlpoly_cell(config, "file", system);
  config.finish();
  const int level = static_cast<int>(levcfg);
  c.sim.add_observer(std::make_unique<SnapshotWriter>(
      "dlpoly_config", config_detail::output_path(c.directory, file), every,
      [names = std::move(names), level](std::ostream& out, const System& s) {
        write_dlpoly_config(out, s, names, level, title(s, "REVCON"));
      }));
}

void read_lammps_data(const TomlTable& data, const ObserverRow& row, ObserverContext& c) {
  const System& system = c.sim.system();
  const std::string file = read_key<std::string>(data, row.key("file"));
  const auto every = read_key<std::uint64_t>(data, row.key("every"));
  const std::string style = data.optional_choice(
      row.key("atom_style").name, c.rotating ? "sphere" : "atomic", {"atomic", "sphere"});
  if (style == "atomic") {
    try {
      std::ostringstream probe;
      write_lammps_data(probe, system, style, "");
    } catch (const Error& e) {
      data.fail("atom_style", e.message(), e.hint());
    }
  }
  if (!system.bodies.empty())
    data.fail("file",
              "a LAMMPS data file written by mesopart holds no rigid bodies (they would be "
              "lost)",
              "keep the run's checkpoint, or its extxyz trajectory (the body column)");
  data.finish();
  c.sim.add_observer(std::make_unique<SnapshotWriter>(
      "lammps_data", config_detail::output_path(c.directory, file), every,
      [style](std::ostream& out, const System& s) {
        write_lammps_data(out, s, style, title(s, "data file") + ", atom_style " + style);
      }));
}

}  // namespace mesopart
