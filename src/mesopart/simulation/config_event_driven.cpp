#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/config_util.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "mesopart/core/error.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"

namespace mesopart {

namespace {

using config_detail::located;
using config_detail::output_path;

namespace fs = std::filesystem;

/// Random insertion at or below this packing fraction is quick; denser sphere starts are
/// reached by compression from here.
constexpr double kInsertionPackingFraction = 0.25;

/// [event_driven.checkpoint]: as [output.checkpoint], counted in samples.
void read_checkpoint_table(const TomlTable& t, const fs::path& dir, EventDrivenSchedule& s) {
  const TomlTable ckpt = t.table("checkpoint");
  if (!ckpt.present()) return;
  s.checkpoint_path = output_path(dir, ckpt.optional<std::string>("file", "checkpoint.bin"));
  s.checkpoint_every = ckpt.optional<std::uint64_t>("every", 0);
  s.checkpoint_final = ckpt.optional<bool>("final", true);
  ckpt.finish();
}

EventDrivenConfig build(const TomlDocument& doc, const BuildOptions& options) {
  const TomlTable root = doc.root();
  EventDrivenConfig config;
  const TomlTable sys = root.table("system");
  const auto seed = sys.optional<std::uint64_t>("seed", 1);
  sys.finish();

  const TomlTable t = root.required_table("event_driven");
  config.shape = t.required_choice("shape", {"sphere", "cube"});
  const bool cubes = config.shape == "cube";
  if (cubes) {
    for (const char* key :
         {"radius", "start_packing_fraction", "growth_rate", "radius_distribution", "large_radius",
          "large_fraction", "lognormal_sigma"})
      t.forbid(key, "it is used only with shape = \"sphere\"");
  } else {
    t.forbid("edge", "it is used only with shape = \"cube\"");
  }
  const auto count = t.required<std::uint64_t>("count", Range::positive());
  if (t.has("mass") && t.has("density"))
    t.fail("density",
           fmt::format("give {} or {}, not both", t.key_path("mass"), t.key_path("density")));
  const double mass = t.optional<double>("mass", 1.0, Range::positive());
  const double kT = t.optional<double>("temperature", 1.0, Range::positive());
  const double phi = t.required<double>(
      "packing_fraction", cubes ? Range::open(0.0, 1.0) : Range::open_closed(0.0, 1.0));
  EventDrivenSchedule& s = config.schedule;
  s.equilibrate = t.optional<double>("equilibrate", 0.0, Range::non_negative());
  s.duration = t.required<double>("time", Range::positive());
  s.sample_every = t.optional<double>("sample_every", s.duration / 100, Range::positive());
  if (s.sample_every > s.duration)
    t.fail("sample_every",
           fmt::format("{} = {} is longer than the run ({} = {})", t.key_path("sample_every"),
                       s.sample_every, t.key_path("time"), s.duration));

  if (cubes) {
    const double edge = t.optional<double>("edge", 1.0, Range::positive());
    const auto n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(count))));
    if (static_cast<std::uint64_t>(n) * n * n != count)
      t.fail("count",
             fmt::format("{} = {} is not a cube number: hard cubes start on an n x n x n "
                         "simple-cubic lattice",
                         t.key_path("count"), count),
             fmt::format("use {} or {}", n * n * n, (n + 1) * (n + 1) * (n + 1)));
    LatticeStartParams params;
    const auto density = t.find<double>("density", Range::positive());
    params.mass = density ? *density * edge * edge * edge : mass;
    params.bodies_per_axis = n;
    params.packing_fraction = phi;
    params.kT = kT;
    params.seed = seed;
    config.simulation = located(t.where("count"), [&] {
      return std::make_unique<EventDrivenSimulation>(HardPolyhedronMD::cube_lattice(edge, params),
                                                     edge);
    });
    s.rdf_length = edge;
  } else {
    // Mono-, bidisperse (a binary mixture) or lognormal (polydisperse) radii, with the keys
    // of [particles]; masses fixed or from a density.
    const RadiusDistribution final_radii = config_detail::read_radius_distribution(t, 0.5);
    const auto density = t.find<double>("density", Range::positive());
    const bool monodisperse =
        final_radii.kind == RadiusDistribution::Kind::mono ||
        (final_radii.kind == RadiusDistribution::Kind::bidisperse &&
         (final_radii.large_fraction == 0.0 || final_radii.large_fraction == 1.0 ||
          final_radii.large_radius == final_radii.radius));
    if (monodisperse && phi > kMonodisperseMaxPackingFraction)
      t.fail("packing_fraction",
             fmt::format("{} = {} is above the densest packing of equal spheres, pi/sqrt(18) = "
                         "{:.4f}",
                         t.key_path("packing_fraction"), phi, kMonodisperseMaxPackingFraction),
             "a hard-sphere fluid freezes above 0.494 and jams near 0.64 when compressed fast");
    const double start_phi =
        t.optional<double>("start_packing_fraction", std::min(phi, kInsertionPackingFraction),
                           Range::open_closed(0.0, 0.5));
    if (start_phi > phi)
      t.fail("start_packing_fraction",
             fmt::format("{} = {} exceeds the target {} = {}: growth only compresses",
                         t.key_path("start_packing_fraction"), start_phi,
                         t.key_path("packing_fraction"), phi));
    System system;
    system.seed = seed;
    const double length =
        box_length_for_packing_fraction(count, final_radii.mean_radius_cubed(), phi);
    system.box = Box({0, 0, 0}, {length, length, length}, {true, true, true});
    // A binary mixture's two sizes are two species ("small", "large": the RDF gives each pair
    // its g(r) and trajectories name them); other distributions are one species "sphere".
    const bool binary = final_radii.kind == RadiusDistribution::Kind::bidisperse && !monodisperse;
    if (binary) {
      system.species.add({"small", mass, final_radii.radius});
      system.species.add({"large", mass, final_radii.large_radius});
    } else {
      system.species.add({"sphere", mass, final_radii.radius});
    }
    // Inserted small enough for start_phi, then grown (all radii by one factor) at phi.
    const double shrink = std::cbrt(start_phi / phi);
    RadiusDistribution radii = final_radii;
    radii.radius *= shrink;
    radii.large_radius *= shrink;
    // A density gives each sphere the mass of its FINAL size (growth keeps masses).
    const ParticleMass m = density
                               ? ParticleMass::from_density(*density / (shrink * shrink * shrink))
                               : ParticleMass::fixed(mass);
    located(t.where("count"), [&] {
      insert_random(system, count, radii, 0, m, seed);
      if (binary) {
        ParticleData& p = system.particles;
        const double middle = 0.5 * (radii.radius + radii.large_radius);
        for (std::size_t i = 0; i < p.n_local(); ++i)
          p.species[i] = (p.radius[i] > middle) == (radii.large_radius > radii.radius) ? 1 : 0;
      }
      assign_maxwell_boltzmann(system.particles, kT, seed, 3);
      return 0;
    });
    if (start_phi < phi) {
      CompressionParams c;
      c.target_packing_fraction = phi;
      c.kT = kT;
      c.diameter_growth_rate = t.optional<double>("growth_rate", 0.1, Range::positive());
      config.compression = c;
    } else {
      t.forbid("growth_rate", "the spheres start at their packing fraction: nothing grows");
    }
    config.simulation =
        located(t.where("count"), [&] { return std::make_unique<EventDrivenSimulation>(system); });
    s.rdf_length = 2.0 * final_radii.radius;
  }

  const TomlTable output = root.table("output");
  const fs::path dir = options.output_directory.empty()
                           ? fs::path(output.optional<std::string>("directory", "."))
                           : fs::path(options.output_directory);
  output.finish();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    output.fail("directory",
                fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message()));
  config.output_directory = dir.string();
  s.thermo_path = output_path(dir, t.optional<std::string>("thermo_file", "thermo.csv"));

  const double half_box = 0.5 * config.simulation->box().length(0) / s.rdf_length;
  const TomlTable rdf = t.table("rdf");
  if (rdf.present()) {
    s.rdf_every = rdf.optional<std::uint64_t>("every", 1, Range::positive());
    s.rdf_r_max = rdf.optional<double>("r_max", half_box, Range::open_closed(0.0, half_box));
    s.rdf_bins = rdf.optional<int>("bins", 100, Range::closed(1, 1e6));
    s.rdf_path = output_path(dir, rdf.optional<std::string>("file", "rdf.csv"));
    rdf.finish();
  }
  const TomlTable msd = t.table("msd");
  if (msd.present()) {
    s.msd_every = msd.optional<std::uint64_t>("every", 1, Range::positive());
    s.msd_path = output_path(dir, msd.optional<std::string>("file", "msd.csv"));
    const auto fit_start = msd.find<double>("fit_start", Range::non_negative());
    const auto fit_end = msd.find<double>("fit_end", Range::positive());
    if (fit_start.has_value() != fit_end.has_value())
      msd.fail(fit_start ? "fit_start" : "fit_end", "give both fit_start and fit_end");
    if (fit_start) {
      if (!(*fit_end > *fit_start))
        msd.fail("fit_end", fmt::format("{} must exceed fit_start", msd.key_path("fit_end")));
      s.msd_fit = std::pair{*fit_start, *fit_end};
      s.msd_fit_path = output_path(dir, msd.optional<std::string>("fit_file", "msd_fit.csv"));
    } else {
      msd.forbid("fit_file", "it is used only with fit_start and fit_end");
    }
    msd.finish();
  }
  const TomlTable traj = t.table("trajectory");
  if (traj.present()) {
    s.trajectory_every = traj.optional<std::uint64_t>("every", 10, Range::positive());
    s.trajectory_path = output_path(dir, traj.optional<std::string>("file", "trajectory.xyz"));
    traj.finish();
  }
  read_checkpoint_table(t, dir, s);
  // What its checkpoints record of this input (checkpoint_fingerprint.hpp). A resume may run
  // longer and change where checkpoints go; everything else is structure, since the outputs
  // are cut back to their size at the checkpoint and continued.
  InputFingerprint fingerprint;
  fingerprint.add("particles", fmt::format("{}", config.simulation->size()));
  add_toml_values(fingerprint, doc, {"event_driven.time", "event_driven.checkpoint", "output"});
  config.simulation->set_fingerprint(std::move(fingerprint));
  t.finish();
  doc.finish();
  return config;
}

}  // namespace

bool is_event_driven_input(const std::string& path) {
  const TomlDocument doc = TomlDocument::from_file(path);
  return doc.root().table("event_driven").present();
}

EventDrivenConfig build_event_driven_from_toml_file(const std::string& path,
                                                    const BuildOptions& options) {
  return build(TomlDocument::from_file(path), options);
}

EventDrivenConfig build_event_driven_from_toml_string(std::string_view text, std::string name,
                                                      const BuildOptions& options) {
  return build(TomlDocument::from_string(text, std::move(name)), options);
}

}  // namespace mesopart
