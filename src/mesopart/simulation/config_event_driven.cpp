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
  const auto n_bodies = static_cast<double>(count);
  // Before anything of size `count` exists (the lattice, the inserted spheres, the engine).
  require_indexable(t, "count", n_bodies);
  require_memory(t, "count", n_bodies, memory_estimate::hard_bodies(n_bodies),
                 fmt::format("the hard-{} engine", config.shape));
  if (t.has("mass") && t.has("density"))
    t.fail("density",
           fmt::format("give {} or {}, not both", t.key_path("mass"), t.key_path("density")));
  const double mass = t.optional<double>("mass", 1.0, Range::positive());
  const double kT = t.optional<double>("temperature", 1.0, Range::positive());
  const double phi = t.required<double>(
      "packing_fraction", cubes ? Range::open(0.0, 1.0) : Range::open_closed(0.0, 1.0));
  if (cubes && phi > kMaxCubePackingFraction)
    t.fail("packing_fraction",
           fmt::format("{} = {} is above {}, the densest start hard cubes can run from: the "
                       "aligned lattice leaves gaps of {:.2g} edges, too narrow for the contact "
                       "search, and collisions grow as 1/gap",
                       t.key_path("packing_fraction"), phi, kMaxCubePackingFraction,
                       1.0 / std::cbrt(phi) - 1.0),
           fmt::format("start at {} or below (a sample comes every few seconds there)",
                       kMaxCubePackingFraction));
  EventDrivenSchedule& s = config.schedule;
  s.equilibrate = t.optional<double>("equilibrate", 0.0, Range::non_negative());
  s.duration = t.required<double>("time", Range::positive());
  s.sample_every = t.optional<double>("sample_every", s.duration / 100, Range::positive());
  if (s.sample_every > s.duration)
    t.fail("sample_every",
           fmt::format("{} = {} is longer than the run ({} = {})", t.key_path("sample_every"),
                       s.sample_every, t.key_path("time"), s.duration));

  // Refuses what cannot finish, before the engine is built; warns of what takes long.
  auto check_work = [&] {
    const EventWork& w = config.work;
    const bool growth =
        w.compression_collisions >= std::max(w.equilibration_collisions, w.run_collisions);
    const char* key = growth                                          ? "growth_rate"
                      : w.equilibration_collisions > w.run_collisions ? "equilibrate"
                                                                      : "time";
    const std::string hint = fmt::format(
        "the estimate is {} bodies x {:.3g} collisions per body per unit time (Enskog/free-volume "
        "rate at packing fraction {}, temperature {}: rate ~ sqrt(kT/m) / size) x the time{}; "
        "lower count, time, equilibrate or temperature, or raise the mass or size",
        count, w.run_collisions > 0 ? 2.0 * w.run_collisions / (n_bodies * s.duration) : 0.0, phi,
        kT, growth ? ", mostly the compression: raise growth_rate" : "");
    const std::string warning = check_event_work(t, key, w, hint);
    if (!warning.empty()) config.warnings.push_back(warning);
  };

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
    // Collisions per cube and time from Z fitted to this engine (run_bounds.hpp).
    const double rate = collision_rate_per_body(hard_cube_z(phi), kT, params.mass, edge);
    config.work.collisions_per_second = cube_collisions_per_second(phi);
    config.work.equilibration_collisions = 0.5 * n_bodies * rate * s.equilibrate;
    config.work.run_collisions = 0.5 * n_bodies * rate * s.duration;
    params.bodies_per_axis = n;
    params.packing_fraction = phi;
    params.kT = kT;
    params.seed = seed;
    check_work();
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
    // The work estimate's inputs: the mean diameter and mass at the final size.
    const double phi_max = monodisperse ? kMonodisperseMaxPackingFraction : 1.0;
    const double diameter = 2.0 * std::cbrt(final_radii.mean_radius_cubed());
    const double sphere_mass =
        density ? *density * (4.0 / 3.0) * std::numbers::pi * final_radii.mean_radius_cubed()
                : mass;
    const double largest_start_radius =
        std::cbrt(start_phi / phi) * (final_radii.kind == RadiusDistribution::Kind::bidisperse
                                          ? std::max(final_radii.radius, final_radii.large_radius)
                                          : 0.5 * diameter);
    const double rate =
        collision_rate_per_body(hard_sphere_z(phi, phi_max), kT, sphere_mass, diameter);
    config.work.collisions_per_second = kSphereCollisionsPerSecond;
    config.work.equilibration_collisions = 0.5 * n_bodies * rate * s.equilibrate;
    config.work.run_collisions = 0.5 * n_bodies * rate * s.duration;
    if (start_phi < phi) {
      CompressionParams c;
      c.target_packing_fraction = phi;
      c.kT = kT;
      c.diameter_growth_rate = t.optional<double>("growth_rate", 0.1, Range::positive());
      const double thermal_speed = std::sqrt(kT / sphere_mass);
      if (c.diameter_growth_rate > kMaxGrowthRateThermal * thermal_speed)
        t.fail("growth_rate",
               fmt::format("{} = {} is {:.3g} times the thermal speed sqrt(kT/m) = {:.4g}: the "
                           "spheres would grow into one another faster than they move apart, "
                           "jam, and the compression would never finish",
                           t.key_path("growth_rate"), c.diameter_growth_rate,
                           c.diameter_growth_rate / thermal_speed, thermal_speed),
               fmt::format("use at most {} sqrt(kT/m) = {:.4g}; 0.1 sqrt(kT/m) is quick and "
                           "gives a relaxed fluid below freezing",
                           kMaxGrowthRateThermal, kMaxGrowthRateThermal * thermal_speed));
      // Collisions of the growth: the rate at the packing fraction and diameter of each moment,
      // integrated over the growth time (the diameters grow linearly in time).
      const double scale = std::cbrt(phi / start_phi);
      const double gamma = c.diameter_growth_rate / (2.0 * largest_start_radius);
      constexpr int kSteps = 256;
      double collisions = 0.0;
      for (int k = 0; k < kSteps; ++k) {
        const double g = 1.0 + (scale - 1.0) * (k + 0.5) / kSteps;  // diameter / start diameter
        const double rate_now = collision_rate_per_body(
            hard_sphere_z(start_phi * g * g * g, phi_max), kT, sphere_mass, diameter / scale * g);
        collisions += 0.5 * n_bodies * rate_now * ((scale - 1.0) / kSteps) / gamma;
      }
      config.work.compression_collisions = collisions;
      // A compression far beyond its estimate has jammed: stop it there (see run_bounds.hpp).
      c.max_collisions_per_particle = std::max(
          kMinCompressionCollisionsPerBody, kCompressionBudgetFactor * collisions / n_bodies);
      config.compression = c;
    } else {
      t.forbid("growth_rate", "the spheres start at their packing fraction: nothing grows");
    }
    check_work();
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
    config.simulation =
        located(t.where("count"), [&] { return std::make_unique<EventDrivenSimulation>(system); });
    s.rdf_length = 2.0 * final_radii.radius;
  }

  const TomlTable output = root.table("output");
  const fs::path dir = options.output_directory.empty()
                           ? fs::path(output.optional<std::string>("directory", "."))
                           : fs::path(options.output_directory);
  output.forbid("h5md",
                "event-driven runs write no H5MD file (only step-based runs do); write the "
                "trajectory with [output.trajectory] (extxyz)");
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
