// [output] and [analysis] of the TOML builder: the writers (thermo, trajectories, VTK, H5MD,
// DL_POLY and LAMMPS files, checkpoints, progress) and the on-the-fly analyses of a run.
#include "mesopart/simulation/config_outputs.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "mesopart/core/error.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/simulation/config_body_analysis.hpp"
#include "mesopart/simulation/config_h5md.hpp"
#include "mesopart/simulation/config_particles.hpp"
#include "mesopart/simulation/config_snapshot_outputs.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/observers/analysis_observers.hpp"
#include "mesopart/simulation/observers/vtk_writer.hpp"
#include "mesopart/simulation/observers/writers.hpp"

namespace mesopart::config_detail {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// [output], [analysis]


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
  const bool append = options.resume;

  const TomlTable thermo = t.table("thermo");
  const auto thermo_every = thermo.optional<std::uint64_t>("every", 100);
  const std::string thermo_file = thermo.optional<std::string>("file", "thermo.csv");
  if (thermo_every > 0)
    sim.add_observer(std::make_unique<ThermoWriter>(output_path(out.directory, thermo_file),
                                                    thermo_every, append,
                                                    !sim.system().bodies.empty()));
  thermo.finish();

  const TomlTable traj = t.table("trajectory");
  if (traj.present()) {
    const std::string format =
        traj.optional_choice("format", "extxyz", {"extxyz", "lammps", "dlpoly_history"});
    const std::string file = traj.optional<std::string>(
        "file", format == "extxyz"   ? "trajectory.xyz"
                : format == "lammps" ? "trajectory.lammpstrj"
                                     : "HISTORY");
    const auto every = traj.optional<std::uint64_t>("every", 1000);
    const std::string path = output_path(out.directory, file);
    if (every > 0) {
      if (format == "extxyz") {
        // Fixed now, from the input's species: a resumed run writes the same columns.
        ExtxyzColumns columns = default_extxyz_columns(sim.system());
        columns.omega = rotating;
        sim.add_observer(std::make_unique<ExtxyzWriter>(path, every, append, std::move(columns)));
      } else if (format == "lammps") {
        sim.add_observer(std::make_unique<LammpsDumpWriter>(path, every, append, rotating));
      }
    }
    if (format == "dlpoly_history") {
      const auto keytrj = traj.optional<std::int64_t>("levcfg", 1);
      if (keytrj < 0 || keytrj > 2)
        traj.fail("levcfg", fmt::format("levcfg = {}: 0 (positions), 1 (and velocities) or 2 "
                                        "(and forces)",
                                        keytrj));
      DlpolyNames names = read_dlpoly_names(traj, sim.system());
      check_dlpoly_cell(traj, "format", sim.system());
      if (every > 0)
        sim.add_observer(std::make_unique<DlpolyHistoryWriter>(
            path, every, append, sim.system(), std::move(names), static_cast<int>(keytrj)));
    }
    traj.finish();
  }

  const TomlTable vtk = t.table("vtk");
  if (vtk.present()) {
    const auto every = vtk.optional<std::uint64_t>("every", 1000);
    const std::string file = vtk.optional<std::string>("file", "trajectory.pvd");
    const bool contacts = vtk.optional<bool>("contacts", false);
    if (contacts && !granular.any())
      vtk.fail("contacts", "contacts = true needs a [granular] contact law");
    if (every > 0) {
      try {
        sim.add_observer(std::make_unique<VtkWriter>(
            output_path(out.directory, file), every, append, rotating,
            contacts ? granular.pair : nullptr, contacts ? granular.walls : nullptr));
      } catch (const Error& e) {
        vtk.fail("file", e.message(), e.hint());
      }
    }
    vtk.finish();
  }
  read_h5md_output(t, out.directory, append, rotating, sim);

  const TomlTable ckpt = t.table("checkpoint");
  if (ckpt.present()) {
    out.checkpoint.enabled = true;
    out.checkpoint.path =
        output_path(out.directory, ckpt.optional<std::string>("file", "checkpoint.bin"));
    out.checkpoint.every = ckpt.optional<std::uint64_t>("every", 0);
    out.checkpoint.write_final = ckpt.optional<bool>("final", true);
    ckpt.finish();
  }

  const TomlTable progress = t.table("progress");
  // 0: no progress lines (as every = 0 turns any other output off).
  out.progress_every =
      progress.optional<std::uint64_t>("every", std::max<std::uint64_t>(1, steps / 100));
  progress.finish();
  read_snapshot_outputs(t, out.directory, rotating, sim);
  read_granular_outputs(t, out.directory, append, granular, sim);
  t.finish();
  return out;
}

std::vector<AnalysisSchedule> analysis_schedules(const TomlTable& analysis) {
  std::vector<AnalysisSchedule> schedules;
  for (const char* name :
       {"rdf", "msd", "granular", "body_rdf", "body_msd", "order", "fibre_network"}) {
    const TomlTable t = analysis.table(name);
    if (!t.present()) continue;
    AnalysisSchedule s;
    s.table = t.path();
    s.where = t.has("start") ? t.where("start") : t.where();
    s.start = t.has("start") ? t.optional<std::uint64_t>("start", 0) : 0;
    s.every = t.optional<std::uint64_t>("every", 100);
    schedules.push_back(std::move(s));
  }
  return schedules;
}

void read_analysis(const TomlTable& root, const fs::path& out_dir, bool append,
                   const GranularParts& granular, Simulation& sim) {
  const TomlTable t = root.table("analysis");
  const System& system = sim.system();

  const TomlTable rdf = t.table("rdf");
  if (rdf.present()) {
    double half_box = HUGE_VAL;
    for (int d = 0; d < 3; ++d)
      if (system.box.periodic(d)) half_box = std::min(half_box, 0.5 * system.box.length(d));
    const auto every = rdf.optional<std::uint64_t>("every", 100, Range::positive());
    const auto start = rdf.optional<std::uint64_t>("start", 0);
    const double r_max_default = std::isfinite(half_box) ? half_box : 0.0;
    const auto r_max = rdf.find<double>("r_max", Range::open_closed(0.0, half_box));
    if (!r_max && !std::isfinite(half_box))
      rdf.fail("r_max",
               fmt::format("{} is required when no axis is periodic", rdf.key_path("r_max")));
    const int bins = rdf.optional<int>("bins", 200, Range::closed(1, 1e6));
    const std::string file = rdf.optional<std::string>("file", "rdf.csv");
    sim.add_observer(std::make_unique<RdfObserver>(output_path(out_dir, file), every, start,
                                                   r_max.value_or(r_max_default), bins,
                                                   species_names(system.species)));
    rdf.finish();
  }

  const TomlTable msd = t.table("msd");
  if (msd.present()) {
    const auto every = msd.optional<std::uint64_t>("every", 100, Range::positive());
    const std::string file = msd.optional<std::string>("file", "msd.csv");
    const auto fit_start = msd.find<double>("fit_start", Range::non_negative());
    const auto fit_end = msd.find<double>("fit_end", Range::positive());
    std::optional<MsdFitWindow> window;
    if (fit_start || fit_end) {
      if (!fit_start)
        msd.fail("fit_end", fmt::format("{} needs {} too", msd.key_path("fit_end"),
                                        msd.key_path("fit_start")));
      if (!fit_end)
        msd.fail("fit_start", fmt::format("{} needs {} too", msd.key_path("fit_start"),
                                          msd.key_path("fit_end")));
      if (!(*fit_end > *fit_start))
        msd.fail("fit_end", fmt::format("{} = {} is out of range: must be > fit_start = {}",
                                        msd.key_path("fit_end"), *fit_end, *fit_start));
      window = MsdFitWindow{*fit_start, *fit_end};
    }
    const std::string fit_file =
        window ? msd.optional<std::string>("fit_file", "msd_fit.csv") : std::string{};
    if (!window) msd.forbid("fit_file", "it is used only with fit_start and fit_end");
    sim.add_observer(
        std::make_unique<MsdObserver>(output_path(out_dir, file), every, window,
                                      window ? output_path(out_dir, fit_file) : std::string{}));
    msd.finish();
  }
  read_granular_analysis(t, out_dir, append, granular, sim);
  read_body_analysis(t, out_dir, append, sim);
  t.finish();
}

}  // namespace mesopart::config_detail
