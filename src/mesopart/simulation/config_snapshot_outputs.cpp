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

DlpolyNames read_dlpoly_names(const TomlTable& table, const System& system) {
  const std::string names = table.optional_choice("names", "element", {"element", "species"});
  try {
    return dlpoly_names(system, names == "species");
  } catch (const Error& e) {
    table.fail("names", e.message(), e.hint());
  }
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

void read_snapshot_outputs(const TomlTable& output, const std::filesystem::path& dir,
                           bool rotating, Simulation& sim) {
  const System& system = sim.system();
  const TomlTable config = output.table("dlpoly_config");
  if (config.present()) {
    const std::string file = config.optional<std::string>("file", "REVCON");
    const auto every = config.optional<std::uint64_t>("every", 0);
    const auto levcfg = config.optional<std::int64_t>("levcfg", 1);
    if (levcfg < 0 || levcfg > 2)
      config.fail("levcfg", fmt::format("levcfg = {}: 0 (positions), 1 (and velocities) or 2 "
                                        "(and forces)",
                                        levcfg));
    DlpolyNames names = read_dlpoly_names(config, system);
    check_dlpoly_cell(config, "file", system);
    config.finish();
    const int level = static_cast<int>(levcfg);
    sim.add_observer(std::make_unique<SnapshotWriter>(
        "dlpoly_config", config_detail::output_path(dir, file), every,
        [names = std::move(names), level](std::ostream& out, const System& s) {
          write_dlpoly_config(out, s, names, level, title(s, "REVCON"));
        }));
  }

  const TomlTable data = output.table("lammps_data");
  if (data.present()) {
    const std::string file = data.optional<std::string>("file", "final.data");
    const auto every = data.optional<std::uint64_t>("every", 0);
    const std::string style =
        data.optional_choice("atom_style", rotating ? "sphere" : "atomic", {"atomic", "sphere"});
    if (style == "atomic")
      try {
        std::ostringstream probe;
        write_lammps_data(probe, system, style, "");
      } catch (const Error& e) {
        data.fail("atom_style", e.message(), e.hint());
      }
    if (!system.bodies.empty())
      data.fail("file",
                "a LAMMPS data file written by mesopart holds no rigid bodies (they would be "
                "lost)",
                "keep the run's checkpoint, or its extxyz trajectory (the body column)");
    data.finish();
    sim.add_observer(std::make_unique<SnapshotWriter>(
        "lammps_data", config_detail::output_path(dir, file), every,
        [style](std::ostream& out, const System& s) {
          write_lammps_data(out, s, style, title(s, "data file") + ", atom_style " + style);
        }));
  }
}

}  // namespace mesopart
