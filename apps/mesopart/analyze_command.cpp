// `mesopart analyze rdf TRAJ ...` and `mesopart analyze msd TRAJ ...`: the same analyses that
// run on the fly, applied afterwards to an extended-XYZ trajectory. The fibre analyses
// (percolation, fibres) are in analyze_fibres_command.cpp.
#include <fmt/format.h>

#include <fstream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "mesopart/analysis/msd.hpp"
#include "mesopart/analysis/rdf.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/extxyz.hpp"

namespace mesopart::cli {

namespace {

struct AnalyzeOptions {
  std::string trajectory;
  std::string out;
  std::size_t skip = 0;   // frames to skip at the start (equilibration)
  std::size_t every = 1;  // use every k-th frame after that
  // rdf
  double r_max = 0.0;
  int bins = 200;
  // msd
  std::string origins = "all";
  double fit_start = -1.0, fit_end = -1.0;
  bool keep_drift = false;
};

std::ofstream open_csv(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error(fmt::format("cannot open '{}' for writing", path), "analyze");
  return out;
}

/// Visits the frames to analyse: after `skip`, every `every`-th.
template <class F>
std::size_t for_each_frame(const AnalyzeOptions& o, F&& visit) {
  ExtxyzReader reader(o.trajectory);
  Frame frame;
  std::size_t index = 0, used = 0;
  while (reader.next(frame)) {
    if (index >= o.skip && (index - o.skip) % std::max<std::size_t>(1, o.every) == 0) {
      visit(frame);
      ++used;
    }
    ++index;
  }
  if (used == 0)
    throw Error(fmt::format("no frames to analyse ({} in the file, --skip {})", index, o.skip),
                o.trajectory);
  return used;
}

int run_rdf(const AnalyzeOptions& o) {
  std::unique_ptr<RdfAccumulator> rdf;
  std::map<std::string, int> species_index;
  std::vector<std::string> names;
  std::vector<int> species;
  const std::size_t used = for_each_frame(o, [&](const Frame& f) {
    if (!rdf) {
      for (const auto& s : f.species)
        if (species_index.emplace(s, static_cast<int>(names.size())).second) names.push_back(s);
      double r_max = o.r_max;
      if (r_max <= 0) {
        double shortest = HUGE_VAL;
        for (int d = 0; d < 3; ++d)
          if (f.box.periodic(d)) shortest = std::min(shortest, f.box.length(d));
        r_max = 0.5 * shortest;
      }
      rdf = std::make_unique<RdfAccumulator>(r_max, o.bins, static_cast<int>(names.size()),
                                             names);
    }
    species.resize(f.species.size());
    for (std::size_t i = 0; i < f.species.size(); ++i) {
      const auto it = species_index.find(f.species[i]);
      if (it == species_index.end())
        throw Error(fmt::format("species '{}' appears after the first frame", f.species[i]),
                    o.trajectory);
      species[i] = it->second;
    }
    rdf->add_frame(f.box, f.x, species);
  });
  auto out = open_csv(o.out);
  rdf->write_csv(out);
  fmt::print(stderr, "mesopart: RDF of {} frames ({} species, r_max {:.4g}, {} bins) -> {}\n",
             used, names.size(), rdf->r_max(), rdf->n_bins(), o.out);
  return 0;
}

int run_msd(const AnalyzeOptions& o) {
  if (o.origins != "all" && o.origins != "single")
    throw Error(fmt::format("--origins '{}' is not 'all' or 'single'", o.origins), "analyze msd");
  MsdAccumulator msd(o.origins == "all" ? MsdOrigins::all : MsdOrigins::single, !o.keep_drift);
  std::vector<Vec3> unwrapped;
  const std::size_t used = for_each_frame(o, [&](const Frame& f) {
    if (!f.has_image)
      throw Error("the trajectory has no image column: MSD needs unwrapped positions",
                  o.trajectory, "write the trajectory with mesopart's extxyz writer");
    if (!f.has_id) throw Error("the trajectory has no id column to match particles", o.trajectory);
    unwrapped.resize(f.x.size());
    for (std::size_t i = 0; i < f.x.size(); ++i) unwrapped[i] = f.box.unwrap(f.x[i], f.image[i]);
    msd.add_frame(f.time, f.id, unwrapped);
  });
  auto out = open_csv(o.out);
  msd.write_csv(out);
  fmt::print(stderr, "mesopart: MSD of {} frames, {} particles -> {}\n", used, msd.particles(),
             o.out);
  if (o.fit_start >= 0 && o.fit_end > o.fit_start) {
    const auto points = msd.results();
    const DiffusionFit fit = fit_diffusion(points, o.fit_start, o.fit_end);
    fmt::print("D = {:.6g} +- {:.2g} (Einstein fit of {} points over t = [{}, {}]; the error "
               "ignores correlations between lags)\n",
               fit.diffusion, fit.diffusion_error, fit.n_points, fit.t_min, fit.t_max);
  }
  return 0;
}

}  // namespace

Command add_analyze_command(CLI::App& app) {
  auto opt = std::make_shared<AnalyzeOptions>();
  CLI::App* sub = app.add_subcommand(
      "analyze", "Analyse a saved extended-XYZ trajectory, or fibre networks (percolation)");
  sub->require_subcommand(1);
  auto common = [&](CLI::App* a, const std::string& default_out) {
    a->add_option("trajectory", opt->trajectory, "Extended-XYZ trajectory")->required();
    opt->out = default_out;
    a->add_option("--out,-o", opt->out, "Output CSV")->capture_default_str();
    a->add_option("--skip", opt->skip, "Frames to skip at the start")->capture_default_str();
    a->add_option("--every", opt->every, "Use every k-th frame")->capture_default_str();
  };
  CLI::App* rdf = sub->add_subcommand("rdf", "Species-resolved radial distribution function");
  common(rdf, "rdf.csv");
  rdf->add_option("--r-max", opt->r_max, "Largest distance (default: half the shortest periodic box length)");
  rdf->add_option("--bins", opt->bins, "Number of bins")->capture_default_str()->check(CLI::PositiveNumber);
  CLI::App* msd = sub->add_subcommand("msd", "Mean-squared displacement and Einstein diffusion");
  msd->add_option("trajectory", opt->trajectory, "Extended-XYZ trajectory")->required();
  msd->add_option("--out,-o", opt->out, "Output CSV (default msd.csv)");
  msd->add_option("--skip", opt->skip, "Frames to skip at the start");
  msd->add_option("--every", opt->every, "Use every k-th frame");
  msd->add_option("--origins", opt->origins, "Time origins: all (window average) or single")
      ->capture_default_str();
  msd->add_option("--fit-start", opt->fit_start, "Start of the Einstein fit window (time)");
  msd->add_option("--fit-end", opt->fit_end, "End of the Einstein fit window (time)");
  msd->add_flag("--keep-drift", opt->keep_drift, "Do not remove the centre-of-mass drift");

  const Command fibres = add_fibre_analyses(sub);

  return [opt, rdf, msd, fibres]() -> int {
    if (const int rc = fibres(); rc >= 0) return rc;
    if (rdf->parsed()) return run_rdf(*opt);
    if (msd->parsed()) {
      if (opt->out == "rdf.csv") opt->out = "msd.csv";
      return run_msd(*opt);
    }
    return 2;
  };
}

}  // namespace mesopart::cli
