#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/config_outputs.hpp"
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
// [[pair]]

/// Values a user may give at each level of a [[pair]] table; absent ones are nullopt.
struct PairValues {
  std::optional<double> epsilon, sigma, n, cutoff;
  std::optional<double> a, gamma;  ///< DPD
};

/// The keys of `style` that may appear both in [[pair]] and in [[pair.coeff]]; the keys of
/// other families are refused with the reason.
PairValues read_pair_values(const TomlTable& t, const PairStyle& style, bool with_cutoff) {
  PairValues v;
  const std::string style_text = fmt::format("it is not used by style = \"{}\"", style.name);
  if (style.takes_epsilon_sigma) {
    v.epsilon = t.find<double>("epsilon", Range::positive());
    v.sigma = t.find<double>("sigma", Range::positive());
  } else {
    t.forbid("epsilon", style.takes_repulsion
                            ? fmt::format("{}; style = \"{}\" sets its strength with a", style_text,
                                          style.name)
                            : style_text);
    t.forbid("sigma", fmt::format("{}; its length scale is the cut-off r_c", style_text));
  }
  if (style.takes_exponent)
    v.n = t.find<double>("n", Range::closed(1, 200));
  else
    t.forbid("n",
             style.takes_thermostat
                 ? fmt::format("{}; the exponent of the DPD weight w_R is 'exponent'", style_text)
                 : style_text);
  if (style.takes_repulsion)
    v.a = t.find<double>("a", Range::non_negative());
  else
    t.forbid("a", style_text);
  if (style.takes_thermostat)
    v.gamma = t.find<double>("gamma", Range::non_negative());
  else
    t.forbid("gamma", style_text);
  if (!with_cutoff) return v;
  if (style.takes_cutoff)
    v.cutoff = t.find<double>("cutoff", Range::positive());
  else
    t.forbid("cutoff", fmt::format("style = \"{}\" is always cut at 2^(1/6) sigma", style.name));
  return v;
}

/// Per-species epsilon and sigma ([[pair.species_params]]) combined by `mixing`, for every
/// species pair; for styles without epsilon and sigma, `global` for every pair.
std::map<std::pair<int, int>, PairValues> mixed_pair_values(const TomlTable& t,
                                                            const PairStyle& style,
                                                            const PairValues& global,
                                                            const SpeciesTable& species) {
  const int ns = species.size();
  std::map<std::pair<int, int>, PairValues> pairs;
  if (!style.takes_epsilon_sigma) {
    const std::string reason = fmt::format(
        "style = \"{}\" has no per-species epsilon or sigma; give a per species "
        "pair in [[pair.coeff]]",
        style.name);
    t.forbid("species_params", reason);
    t.forbid("mixing", reason);
    for (int a = 0; a < ns; ++a)
      for (int b = a; b < ns; ++b) pairs[{a, b}] = global;
    return pairs;
  }
  const std::string mixing = t.optional_choice("mixing", "geometric", {"geometric", "arithmetic"});
  std::vector<PairValues> per_species(static_cast<std::size_t>(ns), global);
  std::vector<bool> seen(static_cast<std::size_t>(ns), false);
  for (const TomlTable& sp : t.tables("species_params")) {
    const int k = species_index(sp, "species", sp.required<std::string>("species"), species);
    if (seen[static_cast<std::size_t>(k)])
      sp.fail("species", fmt::format("species '{}' has two [[pair.species_params]] tables in {}",
                                     species[k].name, t.path()));
    seen[static_cast<std::size_t>(k)] = true;
    const auto eps = sp.find<double>("epsilon", Range::positive());
    const auto sigma = sp.find<double>("sigma", Range::positive());
    if (!eps && !sigma)
      sp.fail("species", fmt::format("{} for '{}' gives neither epsilon nor sigma", sp.path(),
                                     species[k].name));
    if (eps) per_species[static_cast<std::size_t>(k)].epsilon = eps;
    if (sigma) per_species[static_cast<std::size_t>(k)].sigma = sigma;
    sp.finish();
  }

  // Mixed values for every pair; the explicit [[pair.coeff]] go on top.
  auto mix = [&](const std::optional<double>& a, const std::optional<double>& b,
                 bool arithmetic) -> std::optional<double> {
    if (!a || !b) return std::nullopt;
    return arithmetic ? 0.5 * (*a + *b) : std::sqrt(*a * *b);
  };
  for (int a = 0; a < ns; ++a)
    for (int b = a; b < ns; ++b) {
      const PairValues& va = per_species[static_cast<std::size_t>(a)];
      const PairValues& vb = per_species[static_cast<std::size_t>(b)];
      PairValues v = global;
      v.epsilon = mix(va.epsilon, vb.epsilon, false);
      v.sigma = mix(va.sigma, vb.sigma, mixing == "arithmetic");
      pairs[{a, b}] = v;
    }
  return pairs;
}

std::unique_ptr<Interaction> read_pair(const TomlTable& t, const SpeciesTable& species) {
  const std::string name = t.required_choice("style", pair_style_names());
  const PairStyle& style = pair_style(name);
  const PairValues global = read_pair_values(t, style, true);
  bool shift = true;
  if (style.takes_shift)
    shift = t.optional<bool>("shift", true);
  else
    t.forbid("shift", style.takes_epsilon_sigma
                          ? fmt::format("style = \"{}\" is always shifted", style.name)
                          : fmt::format("style = \"{}\" has no energy jump to shift: U(r_c) = 0",
                                        style.name));
  // Thermostat-wide values: one temperature per thermostat, one weight shape.
  double kT = 1.0, weight_exponent = 1.0;
  if (style.takes_thermostat) {
    kT = t.optional<double>("kT", 1.0, Range::non_negative());
    weight_exponent = t.optional<double>("exponent", 1.0, Range::non_negative());
  } else {
    const std::string reason = fmt::format(
        "it is used only by the DPD thermostat styles \"dpd\" and "
        "\"dpd_thermostat\", not by style = \"{}\"",
        style.name);
    t.forbid("kT", reason);
    t.forbid("exponent", reason);
  }

  const int ns = species.size();
  std::map<std::pair<int, int>, PairValues> pairs = mixed_pair_values(t, style, global, species);
  std::map<std::pair<int, int>, std::string> coeff_where;
  std::map<std::pair<int, int>, std::optional<double>> chi;  ///< DPD: given for unlike pairs
  for (const TomlTable& c : t.tables("coeff")) {
    const auto names = c.required<std::vector<std::string>>("species");
    if (names.size() != 2)
      c.fail("species", fmt::format("{} must name two species, e.g. [\"A\", \"B\"]; it has {}",
                                    c.key_path("species"), names.size()));
    int a = species_index(c, "species", names[0], species);
    int b = species_index(c, "species", names[1], species);
    if (a > b) std::swap(a, b);
    if (coeff_where.count({a, b}))
      c.fail("species", fmt::format("species pair ({}, {}) has two [[pair.coeff]] tables in {} "
                                    "(the other at {})",
                                    names[0], names[1], t.path(), coeff_where[{a, b}]));
    coeff_where[{a, b}] = c.where("species");
    const PairValues given = read_pair_values(c, style, true);
    for (const char* key : {"kT", "exponent"})
      if (style.takes_thermostat)
        c.forbid(key,
                 fmt::format("one thermostat has one {}: give it in [[pair]] ({})", key, t.path()));
    if (style.takes_repulsion) {
      const auto x = c.find<double>("chi", Range::any());
      if (x && given.a)
        c.fail("chi", fmt::format("{} gives both a and chi: give one (a_ij = a_ii + {} chi)",
                                  c.path(), kGrootWarrenChiFactor));
      if (x && a == b)
        c.fail("chi",
               fmt::format("{} is for unlike species pairs; ({}, {}) is a like pair",
                           c.key_path("chi"), names[0], names[1]),
               "give a for a like pair");
      if (x) chi[{a, b}] = x;
    } else {
      c.forbid("chi", fmt::format("it is used only by styles \"dpd\" and \"dpd_conservative\", "
                                  "not by style = \"{}\"",
                                  style.name));
    }
    PairValues& v = pairs[{a, b}];
    if (given.epsilon) v.epsilon = given.epsilon;
    if (given.sigma) v.sigma = given.sigma;
    if (given.n) v.n = given.n;
    if (given.cutoff) v.cutoff = given.cutoff;
    if (given.a) v.a = given.a;
    if (given.gamma) v.gamma = given.gamma;
    c.finish();
  }

  auto lacking = [&](int a, int b, const char* what) {
    t.fail("style",
           fmt::format("{} (style = \"{}\") has no {} for species pair ({}, {})", t.path(),
                       style.name, what, species[a].name, species[b].name),
           style.takes_epsilon_sigma
               ? fmt::format("give {} in this [[pair]] table, in [[pair.species_params]] for both "
                             "species, or in a [[pair.coeff]] with species = [\"{}\", \"{}\"]",
                             what, species[a].name, species[b].name)
               : fmt::format("give {} in this [[pair]] table or in a [[pair.coeff]] with "
                             "species = [\"{}\", \"{}\"]",
                             what, species[a].name, species[b].name));
  };
  // Flory-Huggins chi -> a_ij from the like pairs' a (their mean when they differ).
  for (const auto& [ab, x] : chi) {
    const auto [a, b] = ab;
    if (!pairs[{a, a}].a) lacking(a, a, "a (a_ij)");
    if (!pairs[{b, b}].a) lacking(b, b, "a (a_ij)");
    const double a_like = 0.5 * (*pairs[{a, a}].a + *pairs[{b, b}].a);
    const double a_ij = dpd_repulsion_from_chi(a_like, *x);
    if (a_ij < 0.0)
      t.fail("coeff",
             fmt::format("chi = {} for species pair ({}, {}) gives a_ij = {} + {} chi = {:.6g} < 0",
                         *x, species[a].name, species[b].name, a_like, kGrootWarrenChiFactor, a_ij),
             "a negative a attracts without bound; use chi >= -a_ii / 3.27");
    pairs[{a, b}].a = a_ij;
  }

  PairTable<PairCoefficients> table(ns);
  for (const auto& [ab, v] : pairs) {
    const auto [a, b] = ab;
    if (style.takes_epsilon_sigma && !v.epsilon) lacking(a, b, "epsilon");
    if (style.takes_epsilon_sigma && !v.sigma) lacking(a, b, "sigma");
    if (style.takes_exponent && !v.n) lacking(a, b, "n");
    if (style.takes_repulsion && !v.a) lacking(a, b, "a (a_ij)");
    if (style.takes_thermostat && !v.gamma) lacking(a, b, "gamma");
    PairCoefficients c;
    if (v.epsilon) c.epsilon = *v.epsilon;
    if (v.sigma) c.sigma = *v.sigma;
    if (v.n) c.n = *v.n;
    c.cutoff = v.cutoff.value_or(0.0);
    c.shift = shift;
    c.a = v.a.value_or(0.0);
    c.gamma = v.gamma.value_or(0.0);
    c.kT = kT;
    c.weight_exponent = weight_exponent;
    table.set(a, b, c);
  }
  t.finish();
  return located(t.where("style"), [&] { return style.make(table); });
}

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
