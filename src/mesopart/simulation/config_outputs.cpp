// [output] and [analysis] of the TOML builder: the loops over the rows of observer_tables, and
// the readers of the general rows (thermo, trajectories, VTK, checkpoints, progress, rdf, msd).
#include "mesopart/simulation/config_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "mesopart/core/error.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/simulation/config_particles.hpp"
#include "mesopart/simulation/config_snapshot_outputs.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/observers/analysis_observers.hpp"
#include "mesopart/simulation/observers/vtk_writer.hpp"
#include "mesopart/simulation/observers/writers.hpp"

namespace mesopart::config_detail {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// [output], [analysis]: the rows of observer_tables, in their order

Outputs read_output(const TomlTable& root, const BuildOptions& options, std::uint64_t steps,
                    const GranularParts& granular, bool rotating, Simulation& sim) {
  const TomlTable t = root.table("output");
  Outputs out;
  const std::string dir = t.optional<std::string>("directory", ".");
  out.directory =
      options.output_directory.empty() ? fs::path(dir) : fs::path(options.output_directory);
  std::error_code ec;
  fs::create_directories(out.directory, ec);
  if (ec)
    t.fail("directory", fmt::format("cannot create output directory '{}': {}",
                                    out.directory.string(), ec.message()));
  ObserverContext c{.sim = sim,
                    .directory = out.directory,
                    .append = options.resume,
                    .rotating = rotating,
                    .steps = steps,
                    .granular = &granular};
  read_observer_rows(output_rows(), t, c);
  t.finish();
  out.checkpoint = c.checkpoint;
  out.progress_every = c.progress_every;
  return out;
}

std::vector<AnalysisSchedule> analysis_schedules(const TomlTable& analysis) {
  std::vector<AnalysisSchedule> schedules;
  for (const ObserverRow& row : analysis_rows()) {
    const TomlTable t = analysis.table(row.name());
    if (!t.present()) continue;
    // Tables without a start key ([analysis.msd], [analysis.granular]) start at step 0.
    const bool has_start = std::any_of(row.keys.begin(), row.keys.end(),
                                       [](const StyleKey& k) { return k.name == "start"; });
    AnalysisSchedule s;
    s.table = t.path();
    s.where = t.has("start") ? t.where("start") : t.where();
    s.start = has_start && t.has("start") ? read_key<std::uint64_t>(t, row.key("start")) : 0;
    s.every = read_key<std::uint64_t>(t, row.key("every"));
    schedules.push_back(std::move(s));
  }
  return schedules;
}

void read_analysis(const TomlTable& root, const fs::path& out_dir, bool append,
                   const GranularParts& granular, Simulation& sim) {
  const TomlTable t = root.table("analysis");
  ObserverContext c{.sim = sim, .directory = out_dir, .append = append, .granular = &granular};
  read_observer_rows(analysis_rows(), t, c);
  t.finish();
}

// ---------------------------------------------------------------------------------------------
// The rows' readers

void read_thermo(const TomlTable& thermo, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const auto thermo_every = read_key<std::uint64_t>(thermo, row.key("every"));
  const std::string thermo_file = read_key<std::string>(thermo, row.key("file"));
  if (thermo_every > 0)
    sim.add_observer(std::make_unique<ThermoWriter>(output_path(c.directory, thermo_file),
                                                    thermo_every, c.append,
                                                    !sim.system().bodies.empty()));
  thermo.finish();
}

void read_trajectory(const TomlTable& traj, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const std::string format =
      read_choice(traj, row.key("format"), {"extxyz", "lammps", "dlpoly_history"});
  const std::string file = read_key<std::string>(traj, row.key("file"),
                                                 format == "extxyz"   ? "trajectory.xyz"
                                                 : format == "lammps" ? "trajectory.lammpstrj"
                                                                      : "HISTORY");
  const auto every = read_key<std::uint64_t>(traj, row.key("every"));
  const std::string path = output_path(c.directory, file);
  if (every > 0) {
    if (format == "extxyz") {
      // Fixed now, from the input's species: a resumed run writes the same columns.
      ExtxyzColumns columns = default_extxyz_columns(sim.system());
      columns.omega = c.rotating;
      sim.add_observer(std::make_unique<ExtxyzWriter>(path, every, c.append, std::move(columns)));
    } else if (format == "lammps") {
      sim.add_observer(std::make_unique<LammpsDumpWriter>(path, every, c.append, c.rotating));
    }
  }
  if (format == "dlpoly_history") {
    const std::int64_t keytrj = read_levcfg(traj, row.key("levcfg"));
    DlpolyNames names = read_dlpoly_names(traj, row.key("names"), sim.system());
    check_dlpoly_cell(traj, "format", sim.system());
    if (every > 0)
      sim.add_observer(std::make_unique<DlpolyHistoryWriter>(
          path, every, c.append, sim.system(), std::move(names), static_cast<int>(keytrj)));
  }
  traj.finish();
}

void read_vtk(const TomlTable& vtk, const ObserverRow& row, ObserverContext& c) {
  const GranularParts& granular = *c.granular;
  const auto every = read_key<std::uint64_t>(vtk, row.key("every"));
  const std::string file = read_key<std::string>(vtk, row.key("file"));
  const bool contacts = read_key<bool>(vtk, row.key("contacts"));
  if (contacts && !granular.any())
    vtk.fail("contacts", "contacts = true needs a [granular] contact law");
  if (every > 0) {
    try {
      c.sim.add_observer(std::make_unique<VtkWriter>(
          output_path(c.directory, file), every, c.append, c.rotating,
          contacts ? granular.pair : nullptr, contacts ? granular.walls : nullptr));
    } catch (const Error& e) {
      vtk.fail("file", e.message(), e.hint());
    }
  }
  vtk.finish();
}

void read_checkpoint(const TomlTable& ckpt, const ObserverRow& row, ObserverContext& c) {
  c.checkpoint.enabled = true;
  c.checkpoint.path = output_path(c.directory, read_key<std::string>(ckpt, row.key("file")));
  c.checkpoint.every = read_key<std::uint64_t>(ckpt, row.key("every"));
  c.checkpoint.write_final = read_key<bool>(ckpt, row.key("final"));
  ckpt.finish();
}

void read_progress(const TomlTable& progress, const ObserverRow& row, ObserverContext& c) {
  // 0: no progress lines (as every = 0 turns any other output off).
  c.progress_every = read_key<std::uint64_t>(progress, row.key("every"),
                                             std::max<std::uint64_t>(1, c.steps / 100));
  progress.finish();
}

void read_rdf(const TomlTable& rdf, const ObserverRow& row, ObserverContext& c) {
  const System& system = c.sim.system();
  double half_box = HUGE_VAL;
  for (int d = 0; d < 3; ++d)
    if (system.box.periodic(d)) half_box = std::min(half_box, 0.5 * system.box.length(d));
  const auto every = read_key<std::uint64_t>(rdf, row.key("every"));
  const auto start = read_key<std::uint64_t>(rdf, row.key("start"));
  const double r_max_default = std::isfinite(half_box) ? half_box : 0.0;
  const StyleKey& r_max_key = row.key("r_max");
  const auto r_max = rdf.find<double>(r_max_key.name, capped_at(r_max_key.range, half_box));
  if (!r_max && !std::isfinite(half_box))
    rdf.fail("r_max",
             fmt::format("{} is required when no axis is periodic", rdf.key_path("r_max")));
  const int bins = read_key<int>(rdf, row.key("bins"));
  const std::string file = read_key<std::string>(rdf, row.key("file"));
  c.sim.add_observer(std::make_unique<RdfObserver>(output_path(c.directory, file), every, start,
                                                   r_max.value_or(r_max_default), bins,
                                                   species_names(system.species)));
  rdf.finish();
}

void read_msd(const TomlTable& msd, const ObserverRow& row, ObserverContext& c) {
  const auto every = read_key<std::uint64_t>(msd, row.key("every"));
  const std::string file = read_key<std::string>(msd, row.key("file"));
  const auto fit_start = find_key<double>(msd, row.key("fit_start"));
  const auto fit_end = find_key<double>(msd, row.key("fit_end"));
  std::optional<MsdFitWindow> window;
  if (fit_start || fit_end) {
    if (!fit_start)
      msd.fail("fit_end",
               fmt::format("{} needs {} too", msd.key_path("fit_end"), msd.key_path("fit_start")));
    if (!fit_end)
      msd.fail("fit_start",
               fmt::format("{} needs {} too", msd.key_path("fit_start"), msd.key_path("fit_end")));
    if (!(*fit_end > *fit_start))
      msd.fail("fit_end", fmt::format("{} = {} is out of range: must be > fit_start = {}",
                                      msd.key_path("fit_end"), *fit_end, *fit_start));
    window = MsdFitWindow{*fit_start, *fit_end};
  }
  const std::string fit_file =
      window ? read_key<std::string>(msd, row.key("fit_file")) : std::string{};
  if (!window) msd.forbid("fit_file", "it is used only with fit_start and fit_end");
  c.sim.add_observer(
      std::make_unique<MsdObserver>(output_path(c.directory, file), every, window,
                                    window ? output_path(c.directory, fit_file) : std::string{}));
  msd.finish();
}

}  // namespace mesopart::config_detail
