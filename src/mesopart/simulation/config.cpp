#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/config_outputs.hpp"
#include "mesopart/simulation/config_pair.hpp"
#include "mesopart/simulation/config_particles.hpp"
#include "mesopart/simulation/integrator_styles.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>

#include "mesopart/bodies/body_placement.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/integrators/barostat.hpp"
#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/nve_sphere.hpp"
#include "mesopart/integrators/rigid_body.hpp"
#include "mesopart/integrators/shardlow.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/config_bodies.hpp"
#include "mesopart/simulation/config_granular.hpp"
#include "mesopart/simulation/observers/dpd_temperature_check.hpp"
#include "mesopart/simulation/observers/writers.hpp"
#include "mesopart/simulation/run_bounds.hpp"

namespace mesopart {

namespace {

using config_detail::analysis_schedules;
using config_detail::BoxSpec;
using config_detail::located;
using config_detail::Outputs;
using config_detail::output_path;
using config_detail::quoted;
using config_detail::read_analysis;
using config_detail::read_box;
using config_detail::read_output;
using config_detail::read_particles;
using config_detail::read_radius_distribution;
using config_detail::read_species;
using config_detail::species_index;
using config_detail::species_names;

namespace fs = std::filesystem;

/// [barostat] compressibility default: the isothermal compressibility of Groot-Warren DPD
/// water (rho = 3, a = 25, kT = 1: dp/drho = kT kappa^-1 = 16 kT, beta = 1/(rho dp/drho) =
/// 1/48), so tau is about the real relaxation time of such a fluid.
constexpr double kDefaultBarostatCompressibility = 1.0 / 48.0;
/// Steps between the temperature samples of the DPD temperature check.
constexpr std::uint64_t kDpdTemperatureCheckEvery = 10;

// ---------------------------------------------------------------------------------------------
// [integrator], [minimize], [run], [neighbor]

/// The DPD thermostats the [[pair]] tables made, with the table each came from (the
/// integrator choice and the temperature check depend on them).
struct DpdThermostats {
  std::vector<DpdThermostat*> thermostats;
  std::vector<std::string> pair_paths;  ///< "pair[0] (style = \"dpd\")", one per thermostat
  double kT = 0.0;                      ///< their common temperature
};

/// "style = \"a\" or \"b\"": the styles that read `key`, for the refusal of it in others.
std::string styles_reading(const std::string& key) {
  std::vector<std::string> names;
  for (const IntegratorStyle& s : integrator_styles())
    for (const IntegratorKey& k : s.keys)
      if (k.name == key) names.push_back(fmt::format("\"{}\"", s.name));
  return fmt::format("style = {}", fmt::join(names, " or "));
}

/// [integrator], built from its row of integrator_styles(): the checks each row's flags ask for,
/// the keys of other styles refused, this style's keys read with their ranges and defaults.
std::unique_ptr<Integrator> read_integrator(const TomlTable& root, System& system,
                                            const DpdThermostats& dpd) {
  const TomlTable t = root.required_table("integrator");
  std::vector<std::string> names;
  for (const IntegratorStyle& s : integrator_styles()) names.push_back(s.name);
  const IntegratorStyle& style = *find_integrator_style(t.required_choice("style", names));
  if (!system.bodies.empty() && !style.rigid)
    t.fail("style",
           fmt::format("{} = \"{}\" moves free particles only, but [[body]] made {} rigid bodies",
                       t.key_path("style"), style.name, system.bodies.size()),
           "use style = \"rigid_nve\" (NVE, or with a DPD thermostat pair) or "
           "\"rigid_berendsen\" (NVT)");
  for (const IntegratorStyle& other : integrator_styles())
    for (const IntegratorKey& k : other.keys)
      if (std::none_of(style.keys.begin(), style.keys.end(),
                       [&](const IntegratorKey& mine) { return mine.name == k.name; }))
        t.forbid(k.name, "it is used only with " + styles_reading(k.name));
  if (!style.honours_frozen)
    for (int k = 0; k < system.species.size(); ++k)
      if (system.species[k].frozen)
        t.fail("style",
               fmt::format("species '{}' is frozen, which only {} = \"nve_sphere\" honours",
                           system.species[k].name, t.key_path("style")),
               "use style = \"nve_sphere\" (velocity Verlet with rotation, for granular runs)");
  system.dt = t.required<double>("dt", Range::positive());
  if (style.rescales_velocities && !dpd.thermostats.empty())
    t.fail("style",
           fmt::format("{} = \"{}\" rescales velocities, but {} is a DPD thermostat: DPD is the "
                       "thermostat",
                       t.key_path("style"), style.name, dpd.pair_paths.front()),
           style.rigid ? "use style = \"rigid_nve\": with the DPD pair forces acting on the "
                         "member spheres it samples kT and conserves momentum"
                       : "use style = \"dpd_vv\" or \"shardlow\": the dissipative and random "
                         "pair forces hold the temperature at kT without breaking momentum "
                         "conservation");
  if (style.needs_one_dpd_thermostat && dpd.thermostats.size() != 1)
    t.fail("style",
           dpd.thermostats.empty()
               ? fmt::format("{} = \"{}\" integrates the DPD dissipative and random forces, but "
                             "no [[pair]] has them",
                             t.key_path("style"), style.name)
               : fmt::format("{} = \"{}\" integrates one DPD thermostat, but {} [[pair]] tables "
                             "have one ({})",
                             t.key_path("style"), style.name, dpd.thermostats.size(),
                             fmt::join(dpd.pair_paths, ", ")),
           "give exactly one [[pair]] with style = \"dpd\" or \"dpd_thermostat\"");
  IntegratorInputs inputs;
  inputs.thermostats = dpd.thermostats;
  inputs.values = read_style_keys(t, style.keys);
  t.finish();
  return style.make(inputs);
}

/// [barostat]: wraps `inner` in a Berendsen-type barostat that scales the box and the
/// positions (never the velocities); returns `inner` itself when the table is absent.
std::unique_ptr<Integrator> read_barostat(const TomlTable& root, const System& system,
                                          std::unique_ptr<Integrator> inner) {
  const TomlTable t = root.table("barostat");
  if (!t.present()) return inner;
  BarostatParams params;
  params.target_pressure = t.required<double>("pressure");
  params.tau = t.required<double>("tau", Range::positive());
  params.compressibility =
      t.optional<double>("compressibility", kDefaultBarostatCompressibility, Range::positive());
  const std::string coupling =
      t.optional_choice("coupling", "isotropic", {"isotropic", "anisotropic"});
  params.coupling =
      coupling == "isotropic" ? BarostatParams::isotropic : BarostatParams::anisotropic;
  const std::array<bool, 3> periodic{system.box.periodic(0), system.box.periodic(1),
                                     system.box.periodic(2)};
  params.axes = t.optional<std::array<bool, 3>>("axes", periodic);
  bool any = false;
  for (int d = 0; d < 3; ++d) {
    if (params.axes[d] && !periodic[d])
      t.fail("axes",
             fmt::format("{} scales axis {}, which is not periodic", t.key_path("axes"), "xyz"[d]),
             "a barostat moves periodic boundaries only; set that axis to false");
    if (!params.axes[d] && params.coupling == BarostatParams::isotropic) {
      if (!t.has("axes"))
        t.fail("coupling",
               fmt::format("{} = \"isotropic\" scales all three axes, but axis {} is not "
                           "periodic",
                           t.key_path("coupling"), "xyz"[d]),
               "use coupling = \"anisotropic\": it couples the periodic axes only");
      t.fail("axes",
             fmt::format("{} = \"isotropic\" scales all three axes, but {} leaves {} out",
                         t.key_path("coupling"), t.key_path("axes"), "xyz"[d]),
             "use coupling = \"anisotropic\" to couple some axes only");
    }
    any = any || params.axes[d];
  }
  if (!any)
    t.fail("axes", fmt::format("{} couples no axis", t.key_path("axes")),
           "set at least one periodic axis to true");
  if (!(system.dt < params.tau))
    t.fail("tau",
           fmt::format("{} = {} is out of range: must be > dt = {}", t.key_path("tau"), params.tau,
                       system.dt),
           "take tau of hundreds of steps, e.g. 1000 dt");
  t.finish();
  return std::make_unique<BerendsenBarostat>(std::move(inner), params);
}

/// An initial spin ([[species]] or [particles] omega) only means something to an integrator that
/// turns the spheres: elsewhere it would be silently dropped, so it is refused.
void check_spins_used(const TomlTable& root, const System& system, bool turns_spheres) {
  if (turns_spheres) return;
  const std::string style = root.table("integrator").optional<std::string>("style", "");
  const std::string hint =
      "use [integrator] style = \"nve_sphere\" (translation and rotation), or leave omega out";
  const std::vector<TomlTable> species = root.tables("species");
  for (std::size_t k = 0; k < species.size(); ++k)
    if (species[k].has("omega") && norm2(system.species[static_cast<int>(k)].omega) > 0.0)
      species[k].fail("omega",
                      fmt::format("{} gives species '{}' a spin, but style = \"{}\" does not turn "
                                  "spheres",
                                  species[k].key_path("omega"), system.species[static_cast<int>(k)].name,
                                  style),
                      hint);
  const TomlTable particles = root.table("particles");
  if (particles.has("omega"))
    particles.fail("omega",
                   fmt::format("{} gives the particles a spin, but style = \"{}\" does not turn "
                               "spheres",
                               particles.key_path("omega"), style),
                   hint);
}

MinimizePlan read_minimize(const TomlTable& root, double dt, double skin) {
  const TomlTable t = root.table("minimize");
  MinimizePlan plan;
  plan.enabled = t.present() && t.optional<bool>("enabled", true);
  FireOptions& f = plan.fire;
  f.force_tolerance = t.optional<double>("force_tolerance", 1e-4, Range::positive());
  f.max_steps = t.optional<std::uint64_t>("max_steps", 10000, Range::positive());
  f.dt0 = t.optional<double>("dt0", dt, Range::positive());
  f.dt_max = t.optional<double>("dt_max", 10.0 * f.dt0, Range::positive());
  // A FIRE step must not carry a particle past the neighbour-list skin between rebuilds.
  f.max_step_length = t.optional<double>("max_step_length", std::min(0.1, 0.25 * skin),
                                         Range::open_closed(0.0, 0.5 * skin));
  t.finish();
  return plan;
}

/// The particles with their neighbour lists, once the cut-offs and the skin are known and
/// before the first list is built: refused at the key that set the particle count.
void check_list_memory(const TomlTable& root, const System& system,
                       const std::vector<std::unique_ptr<Interaction>>& interactions, double skin) {
  const ParticleData& p = system.particles;
  const double n = static_cast<double>(p.n_local());
  if (n == 0) return;
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i) r_max = std::max(r_max, p.radius[i]);
  double reach = 0.0;
  for (const auto& inter : interactions) {
    for (int a = 0; a < system.species.size(); ++a)
      for (int b = 0; b < system.species.size(); ++b) reach = std::max(reach, inter->cutoff(a, b));
    reach = std::max(reach, inter->radius_factor() * 2.0 * r_max);
  }
  const double bytes = memory_estimate::particles(n) +
                       memory_estimate::neighbor_list(n, n / system.box.volume(), reach + skin);
  const std::vector<TomlTable> bodies = root.tables("body");
  const TomlTable particles = root.table("particles");
  const TomlTable& t = !bodies.empty() ? bodies.front() : particles;
  require_memory(t, t.has("count") ? "count" : "file", n, bytes,
                 fmt::format("{:.4g} particles with neighbour lists to {:.4g} (cut-off + skin)", n,
                             reach + skin));
}

RunConfig build(const TomlDocument& doc, const BuildOptions& options) {
  const TomlTable root = doc.root();
  const fs::path input_dir = fs::path(doc.name()).parent_path();
  RunConfig config;
  config.input_path = doc.name();
  config.resume = options.resume;

  System system;
  const TomlTable sys = root.table("system");
  system.seed = sys.optional<std::uint64_t>("seed", 1);
  sys.finish();

  system.species = read_species(root);
  const BoxSpec box = read_box(root);
  if (!root.tables("substrate").empty()) {
    if (!box.box)
      root.tables("substrate")
          .front()
          .fail("species", "[[substrate]] needs a [box] with lengths (or lo and hi) to cover");
    system.box = *box.box;
    add_substrates(root, system);
  }
  // Bodies before [particles], so that random insertion (a DPD solvent, free spheres) avoids
  // their spheres.
  const BodyParts bodies = add_bodies(root, box.box, box.periodic, input_dir, system);
  std::optional<double> kT;
  if (!bodies.any) {
    kT = read_particles(root, box, input_dir, system, options.start_frame.get());
  } else {
    if (root.table("particles").present()) {
      BoxSpec filled{system.box, box.periodic, box.periodic_given};
      const std::optional<double> particles_kT =
          read_particles(root, filled, input_dir, system, options.start_frame.get(), false);
      const TomlTable particles = root.table("particles");
      if (particles_kT && particles.has("temperature") && bodies.kT && *bodies.kT != *particles_kT)
        particles.fail("temperature",
                       fmt::format("{} = {} differs from the [[body]] temperature {}: velocities "
                                   "are drawn once, for all bodies and particles",
                                   particles.key_path("temperature"), *particles_kT, *bodies.kT));
      if (particles.has("temperature")) kT = particles_kT;
    }
    if (bodies.kT) kT = bodies.kT;
    if (kT)
      located(root.tables("body").front().where(),
              [&] { assign_unit_velocities(system, *kT, system.seed); });
  }
  config.initial_kT = kT.value_or(0.0);
  config.assigned_velocities = kT.has_value();

  std::vector<std::unique_ptr<Interaction>> interactions;
  DpdThermostats dpd;
  for (const TomlTable& p : root.tables("pair")) {
    interactions.push_back(read_pair(p, system.species));
    const std::vector<DpdThermostat*> all = dpd_thermostats(interactions);
    for (std::size_t k = dpd.thermostats.size(); k < all.size(); ++k) {
      DpdThermostat* thermostat = all[k];
      const double pair_kT = thermostat->params()(0, 0).kT;
      if (!dpd.thermostats.empty() && pair_kT != dpd.kT)
        p.fail(p.has("kT") ? "kT" : "style",
               fmt::format("{}.kT = {} differs from kT = {} of {}: one system has one temperature",
                           p.path(), pair_kT, dpd.kT, dpd.pair_paths.front()));
      dpd.thermostats.push_back(thermostat);
      dpd.pair_paths.push_back(
          fmt::format("{} (style = \"{}\")", p.path(), interactions.back()->name()));
      dpd.kT = pair_kT;
    }
  }

  const GranularParts granular = read_granular(root, system, interactions);

  std::unique_ptr<Integrator> inner = read_integrator(root, system, dpd);
  // Only nve_sphere turns free spheres; the rigid styles turn bodies (their members carry the
  // body's angular velocity).
  const bool turns_spheres = inner->name() == "nve_sphere";
  check_spins_used(root, system, turns_spheres);
  std::unique_ptr<Integrator> integrator = read_barostat(root, system, std::move(inner));
  if (granular.any() && integrator->name() != "nve_sphere") {
    const TomlTable it = root.table("integrator");
    it.fail("style",
            fmt::format("{} = \"{}\" does not turn the grains: a [granular] contact law needs "
                        "style = \"nve_sphere\" (translation and rotation)",
                        it.key_path("style"), integrator->name()),
            "use style = \"nve_sphere\"");
  }

  const TomlTable neighbor = root.table("neighbor");
  const double skin = neighbor.optional<double>("skin", 0.3, Range::positive());
  const auto sort_every = neighbor.optional<std::uint64_t>("sort_every", 20);
  neighbor.finish();
  check_list_memory(root, system, interactions, skin);

  config.minimize = read_minimize(root, system.dt, skin);
  if (config.minimize.enabled && bodies.any)
    root.table("minimize")
        .fail(
            "enabled",
            "[minimize] moves particles one by one and would tear the rigid bodies apart",
            "start the bodies apart on their lattice (it never overlaps) and compress them during "
            "the run, e.g. with [barostat]");
  if (options.resume) config.minimize.enabled = false;

  const TomlTable run = root.required_table("run");
  config.steps = run.required<std::uint64_t>("steps");
  config.threads = run.optional<int>("threads", 0, Range::non_negative());
  run.finish();

  config.simulation = std::make_unique<Simulation>(std::move(system));
  Simulation& sim = *config.simulation;
  for (auto& inter : interactions) sim.add_interaction(std::move(inter));
  sim.set_integrator(std::move(integrator));
  sim.neighbor_list().set_skin(skin);
  sim.set_sort_every(sort_every);

  const Outputs out = read_output(root, options, config.steps, granular,
                                  turns_spheres || !sim.system().bodies.empty(), sim);
  config.output_directory = out.directory.string();
  config.checkpoint = out.checkpoint;
  config.progress_every = out.progress_every;
  read_analysis(root, out.directory, options.resume, granular, sim);
  config.analysis_schedules = analysis_schedules(root.table("analysis"));
  // DPD holds T only on average and only for a small enough dt: the run ends with a check.
  if (!dpd.thermostats.empty() && dpd.kT > 0.0)
    sim.add_observer(std::make_unique<DpdTemperatureCheck>(dpd.kT, kDpdTemperatureCheckEvery));
  // The checkpoint writer goes last: a checkpoint taken at step k then holds every other
  // observer's step-k sample, and a run resumed from it (which does not observe step k again)
  // misses nothing.
  if (config.checkpoint.every > 0)
    sim.add_observer(
        std::make_unique<CheckpointWriter>(config.checkpoint.path, config.checkpoint.every));

  // What the checkpoints of this input record of it: the system as built plus every input
  // value. Run control may change on a resume: the run length, the thread count and [output]
  // (which files, how often). dt may too, but it is left out here: the System section records
  // the dt actually used, and load_state reports a change from there.
  InputFingerprint fingerprint;
  add_system_structure(fingerprint, sim.system());
  add_toml_values(fingerprint, doc, {"run.steps", "run.threads", "output"});
  std::erase_if(fingerprint.entries,
                [](const FingerprintEntry& e) { return e.key == "integrator.dt"; });
  sim.set_fingerprint(std::move(fingerprint));

  doc.finish();
  return config;
}

double max_force(const ParticleData& p) {
  double m2 = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) m2 = std::max(m2, norm2(p.f[i]));
  return std::sqrt(m2);
}

}  // namespace

std::vector<std::string> never_recorded_warnings(const RunConfig& config, std::uint64_t first,
                                                 std::uint64_t last) {
  std::vector<std::string> warnings;
  for (const AnalysisSchedule& s : config.analysis_schedules) {
    if (s.every == 0) continue;
    // The first step >= max(start, first) that is a multiple of every.
    const std::uint64_t from = std::max(s.start, first);
    const std::uint64_t due = (from + s.every - 1) / s.every * s.every;
    if (due <= last) continue;
    warnings.push_back(fmt::format(
        "{}: [{}] records nothing and writes no file: with start = {} and every = {} its first "
        "sample would be step {}, past the last step {}",
        s.where, s.table, s.start, s.every, due, last));
  }
  return warnings;
}

RunConfig build_from_toml_file(const std::string& path, const BuildOptions& options) {
  return build(TomlDocument::from_file(path), options);
}

RunConfig build_from_toml_string(std::string_view text, std::string name,
                                 const BuildOptions& options) {
  return build(TomlDocument::from_string(text, std::move(name)), options);
}

MinimizeReport minimize_before_run(RunConfig& config) {
  MinimizeReport report;
  if (!config.minimize.enabled) return report;
  Simulation& sim = *config.simulation;
  // The overlap check of setup() exists to stop runs that would explode; minimising is how
  // such a start is repaired, so it is switched off for the first setup only.
  const double kick_fraction = sim.max_kick_fraction();
  sim.set_max_kick_fraction(HUGE_VAL);
  sim.setup();
  sim.set_max_kick_fraction(kick_fraction);
  report.initial_energy = sim.compute_forces({true, false, false}).energy;
  report.initial_max_force = max_force(sim.system().particles);
  report.fire = minimize_fire(
      sim.system(),
      [&](System&) {
        return sim.compute_forces({true, false, false}).energy;
      },
      config.minimize.fire);
  System& system = sim.system();
  if (config.assigned_velocities && config.initial_kT > 0)
    assign_maxwell_boltzmann(system.particles, config.initial_kT, system.seed,
                             system.constrained_dof);
  sim.setup();
  report.summary = fmt::format(
      "FIRE: {} steps, energy {:.8g} -> {:.8g}, max force {:.4g} -> {:.4g} ({})", report.fire.steps,
      report.initial_energy, report.fire.energy, report.initial_max_force, report.fire.max_force,
      report.fire.converged
          ? fmt::format("converged below {:.4g}", config.minimize.fire.force_tolerance)
          : fmt::format("NOT converged below {:.4g} after max_steps = {}",
                        config.minimize.fire.force_tolerance, config.minimize.fire.max_steps));
  return report;
}

}  // namespace mesopart
