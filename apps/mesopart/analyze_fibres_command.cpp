// `mesopart analyze percolation ...`: the percolation threshold of soft-core fibres by
// finite-size scaling (no input file: the fibres are generated), and
// `mesopart analyze fibres TRAJ ...`: the network of the rods of a saved trajectory, frame by
// frame (clusters, wrapping, conductance), as [analysis.fibre_network] does during a run.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "mesopart/analysis/csv.hpp"
#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/excluded_volume.hpp"
#include "mesopart/fibres/fibre_clusters.hpp"
#include "mesopart/fibres/fibre_conductance.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"
#include "mesopart/fibres/fibre_generation.hpp"
#include "mesopart/fibres/fibre_network_table.hpp"
#include "mesopart/fibres/fibres_from_bodies.hpp"
#include "mesopart/fibres/percolation_threshold.hpp"
#include "mesopart/io/extxyz.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart::cli {

namespace {

constexpr const char* kWhere = "analyze percolation";

struct PercolationOptions {
  double aspect_ratio = 10.0;  // L / D
  double diameter = 1.0;
  std::string lengths = "fixed";  // fixed | uniform | lognormal
  double length_min = 0.0, length_max = 0.0, length_sd = 0.0;
  std::string order = "isotropic";  // isotropic | aligned | cone | maier_saupe
  double s2 = -2.0;                 // for cone and maier_saupe
  double cone_angle_deg = 0.0;      // cone, instead of s2
  std::vector<double> director{0, 0, 1};
  double delta = 0.0;
  std::vector<double> boxes{3, 4, 6, 8};  // in units of the mean length <L>
  std::size_t realisations = 200;
  double eta_max = 0.0;  // 0: 6 x the second-virial estimate
  std::string criterion = "axes";
  double nu = 0.8765;
  std::uint64_t seed = 1;
  std::string out = "percolation";
  int threads = 0;
};

struct FibreFrameOptions {
  std::string trajectory;
  std::string out = "fibre_network.csv";
  std::string per_fibre;  // optional: one row per fibre per frame
  std::size_t skip = 0, every = 1;
  double delta = 0.0;
  std::string axis = "z";
  std::string resistance = "constant";
  double r0 = 1.0, xi = 1.0;
  bool no_conductance = false;
};

std::ofstream open_out(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error(fmt::format("cannot open '{}' for writing", path), "analyze");
  return out;
}

FibreRecipe recipe_of(const PercolationOptions& o) {
  if (!(o.diameter > 0)) throw Error(fmt::format("--diameter {} must be > 0", o.diameter), kWhere);
  if (!(o.aspect_ratio >= 1))
    throw Error(fmt::format("--aspect-ratio {} is below 1", o.aspect_ratio), kWhere,
                "L/D is measured tip to tip: 1 is a sphere");
  FibreRecipe r;
  r.diameter = o.diameter;
  const double mean = o.aspect_ratio * o.diameter;
  if (o.lengths == "fixed") {
    r.lengths = LengthDistribution::fixed(mean);
  } else if (o.lengths == "uniform") {
    r.lengths = LengthDistribution::uniform(o.length_min, o.length_max);
  } else if (o.lengths == "lognormal") {
    r.lengths = LengthDistribution::lognormal(mean, o.length_sd);
  } else {
    throw Error(fmt::format("--lengths '{}' is not fixed, uniform or lognormal", o.lengths), kWhere);
  }
  if (o.director.size() != 3) throw Error("--director takes three numbers", kWhere);
  const Vec3 n{o.director[0], o.director[1], o.director[2]};
  if (o.order == "isotropic") {
    r.orientations = OrientationDistribution::isotropic();
  } else if (o.order == "aligned") {
    r.orientations = OrientationDistribution::aligned(n);
  } else if (o.order == "cone") {
    if (o.cone_angle_deg > 0)
      r.orientations = OrientationDistribution::cone(o.cone_angle_deg * std::numbers::pi / 180, n);
    else if (o.s2 > -2)
      r.orientations = OrientationDistribution::cone_with_s2(o.s2, n);
    else
      throw Error("--order cone needs --cone-angle (degrees) or --s2", kWhere);
  } else if (o.order == "maier_saupe") {
    if (!(o.s2 > -2)) throw Error("--order maier_saupe needs --s2", kWhere);
    r.orientations = OrientationDistribution::maier_saupe(o.s2, n);
  } else {
    throw Error(fmt::format("--order '{}' is not isotropic, aligned, cone or maier_saupe", o.order),
                kWhere);
  }
  r.validate();
  return r;
}

int run_percolation(const PercolationOptions& o) {
#ifdef MESOPART_HAVE_OPENMP
  if (o.threads > 0) omp_set_num_threads(o.threads);
#endif
  const FibreRecipe recipe = recipe_of(o);
  const double mean_volume = recipe.lengths.mean_volume(recipe.diameter);
  const double mean_length = recipe.lengths.mean_length(recipe.diameter);
  if (!(o.delta >= 0)) throw Error(fmt::format("--delta {} is negative", o.delta), kWhere);
  const double v_ex = mean_excluded_volume(recipe, o.delta);
  const double eta_second_virial = mean_volume / v_ex;
  PercolationSweepSettings s;
  for (const double b : o.boxes) s.box_lengths.push_back(b * mean_length);
  s.realisations = o.realisations;
  s.mean_volume = mean_volume;
  s.eta_max = o.eta_max > 0 ? o.eta_max : 6.0 * eta_second_virial;
  s.delta = o.delta;
  s.criterion = wrap_criterion_from_name(o.criterion, kWhere);
  s.nu = o.nu;
  const std::uint64_t seed = o.seed;
  const FibreSource source = [&recipe, seed](double box, std::size_t n, std::uint64_t r) {
    return soft_core_fibres(Box::cube(box), recipe, FibreAmount::of_count(n), seed, r);
  };
  const PercolationSweep sweep = sweep_percolation(source, s);

  // Per box: the threshold numbers; and the wrapping probability curves, one column per box.
  {
    auto out = open_out(o.out + ".csv");
    out << "box_over_length,box,fibres_at_eta_max,samples,censored,eta_half,eta_half_error,"
           "eta_mean,eta_mean_error,width\n";
    for (const BoxThreshold& b : sweep.boxes) {
      out << format_csv_number(b.box_length / mean_length) << ',' << format_csv_number(b.box_length)
          << ',' << b.fibres_at_eta_max << ',' << b.eta_star.size() << ',' << b.censored;
      for (const double v : {b.eta_half, b.eta_half_error, b.eta_mean, b.eta_mean_error, b.width})
        out << ',' << format_csv_number(v);
      out << '\n';
    }
  }
  {
    auto out = open_out(o.out + "_curves.csv");
    out << "eta";
    for (const BoxThreshold& b : sweep.boxes)
      out << ",R_" << format_csv_number(b.box_length / mean_length);
    out << '\n';
    for (std::size_t p = 0; p < sweep.boxes.front().curve_eta.size(); ++p) {
      out << format_csv_number(sweep.boxes.front().curve_eta[p]);
      for (const BoxThreshold& b : sweep.boxes) out << ',' << format_csv_number(b.curve_r[p]);
      out << '\n';
    }
  }
  fmt::print("# soft-core fibres: L/D = {:.4g} (<L> = {:.4g}, D = {:.4g}), order {} (S2 = {:.4f}), "
             "delta = {:.4g}, wrapping criterion {}, {} realisations per box\n",
             mean_length / recipe.diameter, mean_length, recipe.diameter, o.order,
             recipe.orientations.s2(), o.delta, o.criterion, o.realisations);
  for (const BoxThreshold& b : sweep.boxes)
    fmt::print("L_box = {:6.3g} <L>: eta_half = {:.5f} +- {:.5f}   ({} fibres at eta_max = {:.4g})\n",
               b.box_length / mean_length, b.eta_half, b.eta_half_error, b.fibres_at_eta_max,
               s.eta_max);
  if (sweep.boxes.size() >= 2) {
    const ThresholdFit& f = sweep.fit;
    fmt::print("eta_c = {:.5f} +- {:.5f}  (eta_half = eta_c + {:.4g} L^(-1/{}), chi2 = {:.3g} for "
               "{} degrees of freedom)\n",
               f.eta_c, f.error, f.slope, o.nu, f.chi2, f.ndf);
    fmt::print("second virial: <V_ex> = {:.6g}, eta_c(SV) = <v>/<V_ex> = {:.5f}; measured "
               "rho_c <V_ex> = {:.4f}\n",
               v_ex, eta_second_virial, f.eta_c / eta_second_virial);
    fmt::print("phi_c of the fibres' own volume: {:.5f} (soft core: 1 - exp(-eta_c))\n",
               1.0 - std::exp(-f.eta_c));
  }
  fmt::print(stderr, "mesopart: percolation sweep -> {}.csv, {}_curves.csv\n", o.out, o.out);
  return 0;
}

int run_fibre_frames(const FibreFrameOptions& o) {
  const std::string where = "analyze fibres";
  if (o.axis.size() != 1 || o.axis[0] < 'x' || o.axis[0] > 'z')
    throw Error(fmt::format("--axis '{}' is not x, y or z", o.axis), where);
  FibreNetworkTableSettings settings;
  settings.delta = o.delta;
  settings.axis = o.axis[0] - 'x';
  settings.resistor = resistor_model_from_names(o.resistance, o.r0, o.xi, where);
  settings.conductance = !o.no_conductance;
  auto out = open_out(o.out);
  out << fibre_network_header() << '\n';
  std::ofstream per_fibre;
  if (!o.per_fibre.empty()) {
    per_fibre = open_out(o.per_fibre);
    per_fibre << fibre_table_header() << '\n';
  }
  ExtxyzReader reader(o.trajectory);
  Frame frame;
  std::size_t index = 0, used = 0;
  while (reader.next(frame)) {
    if (index >= o.skip && (index - o.skip) % std::max<std::size_t>(1, o.every) == 0) {
      const FibreSet fibres = fibres_from_frame(frame, frame.where);
      out << fibre_network_row(frame.step, frame.time, fibres, settings) << '\n';
      if (per_fibre.is_open()) per_fibre << fibre_table_rows(frame.step, fibres, settings);
      ++used;
    }
    ++index;
  }
  if (used == 0)
    throw Error(fmt::format("no frames to analyse ({} in the file, --skip {})", index, o.skip),
                o.trajectory);
  fmt::print(stderr, "mesopart: fibre network of {} frames -> {}\n", used, o.out);
  return 0;
}

}  // namespace

Command add_fibre_analyses(CLI::App* analyze) {
  auto p = std::make_shared<PercolationOptions>();
  CLI::App* perc = analyze->add_subcommand(
      "percolation", "Percolation threshold of soft-core fibres by finite-size scaling");
  perc->add_option("--aspect-ratio", p->aspect_ratio, "L/D, L tip to tip (1: spheres)")
      ->capture_default_str();
  perc->add_option("--diameter", p->diameter, "D")->capture_default_str();
  perc->add_option("--lengths", p->lengths, "fixed, uniform or lognormal")->capture_default_str();
  perc->add_option("--length-min", p->length_min, "uniform: shortest L");
  perc->add_option("--length-max", p->length_max, "uniform: longest L");
  perc->add_option("--length-sd", p->length_sd, "lognormal: standard deviation of L (mean: "
                                                "--aspect-ratio x D)");
  perc->add_option("--order", p->order, "isotropic, aligned, cone or maier_saupe")
      ->capture_default_str();
  perc->add_option("--s2", p->s2, "cone, maier_saupe: the nematic order S2 of the axes");
  perc->add_option("--cone-angle", p->cone_angle_deg, "cone: half angle in degrees");
  perc->add_option("--director", p->director, "director of the ordered axes")->expected(3);
  perc->add_option("--delta", p->delta, "connectivity distance (surface to surface)")
      ->capture_default_str();
  perc->add_option("--boxes", p->boxes, "cube edges in units of the mean L")
      ->delimiter(',')
      ->capture_default_str();
  perc->add_option("--realisations", p->realisations, "per box")->capture_default_str();
  perc->add_option("--eta-max", p->eta_max,
                   "largest eta generated (default 6 x the second-virial estimate)");
  perc->add_option("--criterion", p->criterion, "wrapping along x, y, z, any, or axes (x, y, z "
                                                "pooled)")
      ->capture_default_str();
  perc->add_option("--nu", p->nu, "correlation-length exponent")->capture_default_str();
  perc->add_option("--seed", p->seed, "random seed")->capture_default_str();
  perc->add_option("--out,-o", p->out, "output prefix: PREFIX.csv and PREFIX_curves.csv")
      ->capture_default_str();
  perc->add_option("--threads", p->threads, "OpenMP threads (realisations run in parallel)");

  auto f = std::make_shared<FibreFrameOptions>();
  CLI::App* frames =
      analyze->add_subcommand("fibres", "Fibre network of the rods of a trajectory, per frame");
  frames->add_option("trajectory", f->trajectory, "Extended-XYZ trajectory (mesopart's)")
      ->required();
  frames->add_option("--out,-o", f->out, "Output CSV")->capture_default_str();
  frames->add_option("--per-fibre", f->per_fibre,
                     "Also write one row per fibre and frame (centre, axis, cluster, current)");
  frames->add_option("--skip", f->skip, "Frames to skip at the start");
  frames->add_option("--every", f->every, "Use every k-th frame");
  frames->add_option("--delta", f->delta, "connectivity distance (surface to surface)")
      ->capture_default_str();
  frames->add_option("--axis", f->axis, "conductance axis x, y or z")->capture_default_str();
  frames->add_option("--resistance", f->resistance, "constant or tunnelling")
      ->capture_default_str();
  frames->add_option("--r0", f->r0, "contact resistance R0")->capture_default_str();
  frames->add_option("--xi", f->xi, "tunnelling length (R = R0 exp(gap / xi))")
      ->capture_default_str();
  frames->add_flag("--no-conductance", f->no_conductance, "Clusters and wrapping only");

  return [p, perc, f, frames]() -> int {
    if (perc->parsed()) return run_percolation(*p);
    if (frames->parsed()) return run_fibre_frames(*f);
    return -1;
  };
}

}  // namespace mesopart::cli
