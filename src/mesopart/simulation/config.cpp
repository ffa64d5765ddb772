#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/config_util.hpp"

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
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/dlpoly_config.hpp"
#include "mesopart/io/lammps_data.hpp"
#include "mesopart/simulation/config_snapshot_outputs.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/particles/elements.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/config_bodies.hpp"
#include "mesopart/simulation/config_body_analysis.hpp"
#include "mesopart/simulation/config_granular.hpp"
#include "mesopart/simulation/config_h5md.hpp"
#include "mesopart/simulation/observers/analysis_observers.hpp"
#include "mesopart/simulation/observers/dpd_temperature_check.hpp"
#include "mesopart/simulation/observers/vtk_writer.hpp"
#include "mesopart/simulation/observers/writers.hpp"
#include "mesopart/simulation/run_bounds.hpp"

namespace mesopart {

namespace {

using config_detail::located;
using config_detail::output_path;
using config_detail::read_radius_distribution;

namespace fs = std::filesystem;

/// Densest sphere packing (fcc/hcp), pi / sqrt(18): a lattice packing fraction must stay below.
constexpr double kMaxLatticePackingFraction = 0.74;
/// Random sequential insertion jams near 0.38; 0.5 is refused up front as hopeless.
constexpr double kMaxRandomPackingFraction = 0.5;
/// The most tries [particles] max_attempts may give one sphere before insertion gives up.
constexpr double kMaxInsertionAttempts = 1e8;
/// [barostat] compressibility default: the isothermal compressibility of Groot-Warren DPD
/// water (rho = 3, a = 25, kT = 1: dp/drho = kT kappa^-1 = 16 kT, beta = 1/(rho dp/drho) =
/// 1/48), so tau is about the real relaxation time of such a fluid.
constexpr double kDefaultBarostatCompressibility = 1.0 / 48.0;
/// Steps between the temperature samples of the DPD temperature check.
constexpr std::uint64_t kDpdTemperatureCheckEvery = 10;

double sphere_volume_factor() {
  return 4.0 / 3.0 * std::numbers::pi;
}

std::string quoted(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + fmt::format("'{}'", n);
  return s;
}

std::vector<std::string> species_names(const SpeciesTable& species) {
  std::vector<std::string> names;
  for (const auto& s : species.all()) names.push_back(s.name);
  return names;
}

/// Index of species `name` read from `key` of `t`, with an error that lists the species.
int species_index(const TomlTable& t, std::string_view key, const std::string& name,
                  const SpeciesTable& species) {
  const int k = species.find(name);
  if (k < 0) {
    const std::string near = nearest_word(name, species_names(species));
    t.fail(key, fmt::format("unknown species '{}' in {}", name, t.key_path(key)),
           near.empty()
               ? fmt::format("species defined in [[species]]: {}", quoted(species_names(species)))
               : fmt::format("did you mean '{}'? Species defined in [[species]]: {}", near,
                             quoted(species_names(species))));
  }
  return k;
}

// ---------------------------------------------------------------------------------------------
// [[species]], [box]

SpeciesTable read_species(const TomlTable& root) {
  const std::vector<TomlTable> tables = root.tables("species");
  if (tables.empty())
    throw Error("no [[species]] given: at least one species is required", root.where("species"),
                "add\n  [[species]]\n  name = \"A\"");
  SpeciesTable species;
  for (const TomlTable& t : tables) {
    Species s;
    s.name = t.required<std::string>("name");
    if (s.name.empty() || s.name.find_first_of(" \t\"'") != std::string::npos)
      t.fail("name",
             fmt::format("{} = \"{}\" is not a valid species name", t.key_path("name"), s.name),
             "use a non-empty name without spaces or quotes, e.g. \"A\"");
    if (species.find(s.name) >= 0)
      t.fail("name", fmt::format("species '{}' is defined twice", s.name));
    s.mass = t.optional<double>("mass", 1.0, Range::positive());
    s.radius = t.optional<double>("radius", 0.5, Range::positive());
    s.frozen = t.optional<bool>("frozen", false);
    s.element = t.optional<std::string>("element", "");
    if (t.has("element") && !is_element_symbol(s.element))
      t.fail("element",
             fmt::format("{} = \"{}\" is not a chemical element symbol", t.key_path("element"),
                         s.element),
             "trajectories write it in the species column, which ASE reads as an element: give "
             "a symbol such as \"Si\" or \"Ar\" (capital first letter), or leave the key out");
    if (s.frozen) {
      t.forbid("omega", "a frozen species does not turn");
      s.move_velocity = t.optional<Vec3>("move_velocity", Vec3{});
      s.move_start = t.optional<double>("move_start", 0.0, Range::non_negative());
    } else {
      s.omega = t.optional<Vec3>("omega", Vec3{});
      t.forbid("move_velocity",
               "only a frozen species (frozen = true) moves at a prescribed "
               "velocity");
      t.forbid("move_start",
               "only a frozen species (frozen = true) moves at a prescribed "
               "velocity");
    }
    species.add(s);
    t.finish();
  }
  return species;
}

struct BoxSpec {
  std::optional<Box> box;  ///< when lengths or lo/hi were given
  std::array<bool, 3> periodic{true, true, true};
  bool periodic_given = false;  ///< [box] periodic was given (it then overrides a file's pbc)
};

BoxSpec read_box(const TomlTable& root) {
  const TomlTable t = root.table("box");
  BoxSpec spec{std::nullopt, {true, true, true}, t.has("periodic")};
  spec.periodic = t.optional<std::array<bool, 3>>("periodic", {true, true, true});
  const auto lengths = t.find<Vec3>("lengths", Range::positive());
  const bool has_lo = t.has("lo"), has_hi = t.has("hi");
  if (lengths) {
    if (has_lo || has_hi)
      t.fail(has_lo ? "lo" : "hi",
             fmt::format("give either {} or lo and hi, not both", t.key_path("lengths")));
    spec.box = Box({0, 0, 0}, *lengths, spec.periodic);
  } else if (has_lo || has_hi) {
    const Vec3 lo = t.required<Vec3>("lo");
    const Vec3 hi = t.required<Vec3>("hi");
    for (int d = 0; d < 3; ++d)
      if (!(hi[d] > lo[d]))
        t.fail("hi", fmt::format("{} = [{}, {}, {}] must exceed lo = [{}, {}, {}] on every axis "
                                 "(axis {} does not)",
                                 t.key_path("hi"), hi.x, hi.y, hi.z, lo.x, lo.y, lo.z, "xyz"[d]));
    spec.box = Box(lo, hi, spec.periodic);
  }
  t.finish();
  return spec;
}

// ---------------------------------------------------------------------------------------------
// [particles]

/// The species a [particles] table fills and how many of each (composition weights given as
/// relative number fractions, split by largest remainder so the counts add up exactly).
struct SpeciesMix {
  std::vector<int> species;
  std::vector<std::size_t> counts;
};

SpeciesMix read_mix(const TomlTable& t, const SpeciesTable& table, std::size_t count) {
  SpeciesMix mix;
  const auto names = t.optional<std::vector<std::string>>("species", {table[0].name});
  if (names.empty()) t.fail("species", fmt::format("{} is empty", t.key_path("species")));
  for (const auto& name : names) {
    const int k = species_index(t, "species", name, table);
    if (std::find(mix.species.begin(), mix.species.end(), k) != mix.species.end())
      t.fail("species",
             fmt::format("species '{}' is listed twice in {}", name, t.key_path("species")));
    mix.species.push_back(k);
  }
  std::vector<double> weights(names.size(), 1.0);
  if (names.size() > 1) {
    weights = t.required<std::vector<double>>("composition", Range::positive());
    if (weights.size() != names.size())
      t.fail("composition",
             fmt::format("{} has {} entries but {} lists {} species", t.key_path("composition"),
                         weights.size(), t.key_path("species"), names.size()));
  } else {
    t.forbid("composition", "it is used only when species lists several names");
  }
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> remainder(weights.size());
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < weights.size(); ++k) {
    const double exact = static_cast<double>(count) * weights[k] / total;
    mix.counts.push_back(static_cast<std::size_t>(std::floor(exact)));
    remainder[k] = exact - std::floor(exact);
    assigned += mix.counts.back();
  }
  while (assigned < count) {
    const auto k = static_cast<std::size_t>(std::max_element(remainder.begin(), remainder.end()) -
                                            remainder.begin());
    ++mix.counts[k];
    remainder[k] = -1.0;
    ++assigned;
  }
  return mix;
}

/// Mean r^3 over the particles of the mix (for volumes from packing fractions).
double mean_radius_cubed(const SpeciesMix& mix, const SpeciesTable& table) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < mix.species.size(); ++k) {
    sum += static_cast<double>(mix.counts[k]) * std::pow(table[mix.species[k]].radius, 3);
    n += mix.counts[k];
  }
  return sum / static_cast<double>(n);
}

/// A cube of the given side with the [box] periodicity.
Box cube(double length, const BoxSpec& box) {
  return Box({0, 0, 0}, {length, length, length}, box.periodic);
}

void fill_lattice(const TomlTable& t, const BoxSpec& box_spec, System& system) {
  const std::string type_name = t.required_choice("lattice", {"sc", "bcc", "fcc"});
  const LatticeType type = lattice_type_from_name(type_name);
  const auto count = t.required<std::uint64_t>("count", Range::positive());
  // Before anything of size `count` exists (the species split, the lattice sites).
  require_indexable(t, "count", static_cast<double>(count));
  require_memory(t, "count", static_cast<double>(count),
                 memory_estimate::particles(static_cast<double>(count)) +
                     static_cast<double>(count) * sizeof(Vec3),
                 "the particle arrays and the lattice sites");
  const SpeciesMix mix = read_mix(t, system.species, count);
  Box box;
  if (box_spec.box) {
    const char* reason = "the [box] lengths fix the density; give one or the other";
    t.forbid("number_density", reason);
    t.forbid("packing_fraction", reason);
    box = *box_spec.box;
  } else {
    const auto density = t.find<double>("number_density", Range::positive());
    const auto phi =
        t.find<double>("packing_fraction", Range::open(0.0, kMaxLatticePackingFraction));
    if (density && phi)
      t.fail("packing_fraction",
             fmt::format("give either {} or {}, not both", t.key_path("number_density"),
                         t.key_path("packing_fraction")));
    if (!density && !phi)
      t.fail("count", fmt::format("{} needs {} or {} (or a [box] with lengths) to size the box",
                                  t.key_path("lattice"), t.key_path("number_density"),
                                  t.key_path("packing_fraction")));
    const double rho =
        density ? *density
                : *phi / (sphere_volume_factor() * mean_radius_cubed(mix, system.species));
    box = cube(std::cbrt(static_cast<double>(count) / rho), box_spec);
  }
  const std::vector<Vec3> sites =
      located(t.where("lattice"), [&] { return lattice_for_count(type, count, box); });
  // Species spread evenly along the site order: each site goes to the species furthest behind
  // its share (no random numbers, so the crystal is the same for every seed).
  std::vector<std::size_t> placed(mix.species.size(), 0);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    std::size_t best = 0;
    double best_deficit = -HUGE_VAL;
    for (std::size_t k = 0; k < mix.species.size(); ++k) {
      if (placed[k] >= mix.counts[k]) continue;
      const double deficit = static_cast<double>(mix.counts[k]) * static_cast<double>(i + 1) /
                                 static_cast<double>(count) -
                             static_cast<double>(placed[k]);
      if (deficit > best_deficit) {
        best_deficit = deficit;
        best = k;
      }
    }
    ++placed[best];
    const Species& s = system.species[mix.species[best]];
    system.particles.add(sites[i], {}, s.mass, s.radius, mix.species[best],
                         static_cast<std::int64_t>(i));
  }
  system.box = box;
}

void fill_random(const TomlTable& t, const BoxSpec& box_spec, System& system) {
  const auto count = t.required<std::uint64_t>("count", Range::positive());
  // Before anything of size `count` exists (the radii drawn, the positions placed).
  require_indexable(t, "count", static_cast<double>(count));
  require_memory(t, "count", static_cast<double>(count),
                 memory_estimate::particles(static_cast<double>(count)) +
                     static_cast<double>(count) * (sizeof(double) + sizeof(Vec3)),
                 "the particle arrays and the insertion's radii and positions");
  const SpeciesMix mix = read_mix(t, system.species, count);
  const auto mass_density = t.find<double>("mass_density", Range::positive());
  InsertionOptions options;
  const auto region_lo = t.find<Vec3>("region_lo");
  const auto region_hi = t.find<Vec3>("region_hi");
  if (region_lo.has_value() != region_hi.has_value())
    t.fail(region_lo ? "region_lo" : "region_hi",
           fmt::format("{} and {} go together", t.key_path("region_lo"), t.key_path("region_hi")));
  if (region_lo) {
    for (int d = 0; d < 3; ++d)
      if (!((*region_hi)[d] > (*region_lo)[d]))
        t.fail("region_hi", fmt::format("{} must exceed {} on every axis ({}: {} <= {})",
                                        t.key_path("region_hi"), t.key_path("region_lo"), "xyz"[d],
                                        (*region_hi)[d], (*region_lo)[d]));
    options.region = InsertionRegion{*region_lo, *region_hi};
  }
  // Bounded: the tries for one sphere run back to back (~0.1 us each), so 1e8 is seconds.
  options.max_attempts_per_sphere = t.optional<std::uint64_t>(
      "max_attempts", options.max_attempts_per_sphere, Range::closed(1, kMaxInsertionAttempts));

  // One radius distribution per species: the [particles] keys for a single species, the
  // species radius (mono) for a mixture.
  std::vector<RadiusDistribution> radii;
  if (mix.species.size() == 1) {
    radii.push_back(read_radius_distribution(t, system.species[mix.species[0]].radius));
  } else {
    for (const char* key :
         {"radius_distribution", "radius", "large_radius", "large_fraction", "lognormal_sigma"})
      t.forbid(key, "with several species each uses its [[species]] radius");
    for (int s : mix.species) radii.push_back(RadiusDistribution::mono(system.species[s].radius));
  }

  if (box_spec.box) {
    t.forbid("packing_fraction",
             "the [box] lengths fix the packing fraction; give one or the "
             "other");
    system.box = *box_spec.box;
  } else {
    const auto phi =
        t.find<double>("packing_fraction", Range::open_closed(0.0, kMaxRandomPackingFraction));
    if (!phi)
      t.fail("count", fmt::format("source = \"random\" needs {} (or a [box] with lengths) to "
                                  "size the box",
                                  t.key_path("packing_fraction")));
    double r3 = 0;
    for (std::size_t k = 0; k < radii.size(); ++k)
      r3 += static_cast<double>(mix.counts[k]) * radii[k].mean_radius_cubed();
    r3 /= static_cast<double>(count);
    system.box = cube(box_length_for_packing_fraction(count, r3, *phi), box_spec);
  }
  // Largest spheres first: small ones fill the gaps that large ones would not fit into.
  std::vector<std::size_t> order(mix.species.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return radii[a].mean_radius_cubed() > radii[b].mean_radius_cubed();
  });
  for (const std::size_t k : order) {
    if (mix.counts[k] == 0) continue;
    const Species& s = system.species[mix.species[k]];
    const ParticleMass mass =
        mass_density ? ParticleMass::from_density(*mass_density) : ParticleMass::fixed(s.mass);
    located(t.where("source"), [&] {
      insert_random(system, mix.counts[k], radii[k], mix.species[k], mass, system.seed, options);
    });
  }
}

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

/// Per-particle columns a file may carry that describe no state of a particle here: forces and
/// per-atom energies (recomputed from the positions) and OVITO's display properties.
bool derived_column(const std::string& name) {
  static const std::array<std::string_view, 8> derived{
      "force", "forces", "energies", "local_energy", "color", "transparency", "selection",
      "structure_type"};
  return std::find(derived.begin(), derived.end(), lowercase(name)) != derived.end();
}

/// A column the reader keeps none of (Frame::other_columns) would be state silently lost: a
/// rigid-body membership, an orientation, a charge. Refused unless derived or listed in
/// `ignored` (ignore_columns).
void check_columns_used(const TomlTable& t, const std::string& path, const Frame& frame,
                        const std::vector<std::string>& ignored) {
  // The reader keeps the body column for trajectory analyses, but a System built from a frame
  // does not use it: to this check it is unused.
  std::vector<std::string> unused = frame.other_columns;
  if (frame.has_body) unused.push_back("body");
  for (const std::string& name : ignored)
    if (std::find(unused.begin(), unused.end(), name) == unused.end())
      t.fail("ignore_columns",
             fmt::format("{} lists '{}', but '{}' has no such column that would be ignored",
                         t.key_path("ignore_columns"), name, path),
             unused.empty()
                 ? std::string("the file has no unused columns: leave ignore_columns out")
                 : fmt::format("its unused columns are {}", quoted(unused)));
  for (const std::string& name : unused) {
    if (derived_column(name) ||
        std::find(ignored.begin(), ignored.end(), name) != ignored.end())
      continue;
    const std::string lower = lowercase(name);
    const std::string why =
        lower == "body" || lower == "orientation"
            ? "particles read from a file are free spheres (rigid bodies come from [[body]]), "
              "so their body membership and orientation would be lost"
            : "mesopart reads id, species, species_name, pos, velo or momenta, mass or masses, "
              "radius, image and omega, and would drop this column's values";
    throw Error(fmt::format("column '{}' of '{}' is not used: {}", name, path, why),
                frame.where,
                fmt::format("to start from the file anyway, add ignore_columns = [\"{}\"] to "
                            "[particles]",
                            name));
  }
}

Frame read_extxyz_start(const TomlTable& t, const fs::path& path);
void apply_start_frame(const TomlTable& t, const BoxSpec& box_spec, const fs::path& path,
                       Frame chosen, System& system);

void fill_from_file(const TomlTable& t, const BoxSpec& box_spec, const fs::path& input_dir,
                    System& system) {
  const std::string file = t.required<std::string>("file");
  const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : input_dir / file;
  if (!fs::exists(path))
    t.fail("file", fmt::format("cannot open particle file '{}'", path.string()),
           "relative paths are taken from the input file's directory");
  for (const char* key : {"count", "lattice", "number_density", "packing_fraction", "species",
                          "composition", "radius_distribution"})
    t.forbid(key, "source = \"file\" takes the particles from the file");
  // LAMMPS data files by their usual names (data.*, *.data, *.lmp), extxyz otherwise.
  const std::string name = path.filename().string();
  const bool looks_lammps = name.rfind("data.", 0) == 0 || path.extension() == ".data" ||
                            path.extension() == ".lmp";
  // DL_POLY names its configurations CONFIG (input) and REVCON (the run's last frame).
  const bool looks_dlpoly = name.rfind("CONFIG", 0) == 0 || name.rfind("REVCON", 0) == 0;
  const std::string format = t.optional_choice(
      "format", looks_lammps ? "lammps_data" : looks_dlpoly ? "dlpoly_config" : "extxyz",
      {"extxyz", "lammps_data", "dlpoly_config"});
  Frame chosen;
  if (format == "dlpoly_config") {
    t.forbid("frame", "a DL_POLY CONFIG holds one configuration");
    t.forbid("ignore_columns", "a CONFIG's records are fixed by its levcfg");
    bool has_cell = true;
    chosen = read_dlpoly_config(path.string(), has_cell);
    if (!has_cell && !box_spec.box)
      t.fail("file",
             fmt::format("'{}' has imcon = 0 (no periodic cell), so it gives no box",
                         path.string()),
             "give the box in [box] (lo and hi, or lengths)");
  } else if (format == "lammps_data") {
    t.forbid("frame", "a LAMMPS data file holds one configuration");
    t.forbid("ignore_columns", "a LAMMPS data file's columns are fixed by its atom style");
    const std::string style = t.optional<std::string>("atom_style", "");
    if (t.has("atom_style") && !is_lammps_atom_style(style))
      t.fail("atom_style",
             fmt::format("atom_style = \"{}\": mesopart reads atomic, sphere, charge, molecular "
                         "and full",
                         style));
    chosen = read_lammps_data(path.string(), system.species, style);
  } else {
    chosen = read_extxyz_start(t, path);
  }
  apply_start_frame(t, box_spec, path, std::move(chosen), system);
}

Frame read_extxyz_start(const TomlTable& t, const fs::path& path) {
  const auto frame_index = t.optional<std::int64_t>("frame", 0);
  const auto ignored = t.optional<std::vector<std::string>>("ignore_columns", {});

  ExtxyzReader reader(path.string());
  // frame >= 0 counts from the start; frame < 0 from the end (-1 = the last frame).
  const std::size_t keep = frame_index < 0 ? static_cast<std::size_t>(-frame_index) : 1;
  std::deque<Frame> frames;
  std::int64_t read = 0;
  Frame frame;
  while (reader.next(frame)) {
    if (frame_index >= 0 && read == frame_index) {
      frames.push_back(std::move(frame));
      break;
    }
    ++read;
    if (frame_index < 0) {
      frames.push_back(frame);
      if (frames.size() > keep) frames.pop_front();
    }
  }
  if (frames.empty() || (frame_index < 0 && frames.size() < keep))
    t.fail("frame",
           fmt::format("{} = {} but '{}' holds only {} frame(s)", t.key_path("frame"), frame_index,
                       path.string(), read),
           "frame = 0 is the first frame, frame = -1 the last");
  Frame chosen = std::move(frames.front());
  check_columns_used(t, path.string(), chosen, ignored);
  return chosen;
}

void apply_start_frame(const TomlTable& t, const BoxSpec& box_spec, const fs::path& path,
                       Frame chosen, System& system) {
  if (box_spec.box) {
    chosen.box = *box_spec.box;
  } else if (box_spec.periodic_given) {
    chosen.box = Box(chosen.box.lo(), chosen.box.hi(), box_spec.periodic);
  }
  SpeciesTable species = system.species;
  const int declared = species.size();
  System loaded = system_from_frame(chosen, species);
  if (species.size() != declared)
    t.fail("file",
           fmt::format("'{}' holds species '{}', which no [[species]] defines", path.string(),
                       species[declared].name),
           fmt::format("the species defined are {}", quoted(species_names(system.species))));
  // Without an omega column the particles start with their species' spin.
  if (!chosen.has_omega)
    for (std::size_t i = 0; i < loaded.particles.n_local(); ++i)
      loaded.particles.omega[i] = system.species[loaded.particles.species[i]].omega;
  system.box = loaded.box;
  system.particles = std::move(loaded.particles);
  // A file starts a new run: the clock restarts whatever Step/Time the frame carries.
  system.step = 0;
  system.time = 0.0;
}

/// Fills system.particles and system.box; returns the temperature to draw velocities at, if
/// any.
std::optional<double> read_particles(const TomlTable& root, const BoxSpec& box,
                                     const fs::path& input_dir, System& system,
                                     const Frame* arrays, bool assign_velocities = true) {
  const TomlTable t = root.required_table("particles");
  const std::string source =
      t.required_choice("source", {"lattice", "random", "file", "arrays"});
  if (source == "arrays") {
    if (!arrays)
      t.fail("source",
             "source = \"arrays\" takes the particles the Python API passes "
             "(mesopart.Simulation.from_dict(..., particles=...))",
             "from a file: source = \"file\"");
    if (!box.box)
      t.fail("source", "source = \"arrays\" needs a [box] (lengths, or lo and hi)");
  }
  if (source != "random")
    for (const char* key :
         {"radius_distribution", "radius", "large_radius", "large_fraction", "lognormal_sigma",
          "mass_density", "max_attempts", "region_lo", "region_hi"})
      t.forbid(key, "it is used only with source = \"random\"");
  if (source != "lattice") t.forbid("lattice", "it is used only with source = \"lattice\"");
  if (source != "file") {
    t.forbid("format", "it is used only with source = \"file\"");
    t.forbid("atom_style", "it is used only with source = \"file\"");
    t.forbid("file", "it is used only with source = \"file\"");
    t.forbid("frame", "it is used only with source = \"file\"");
    t.forbid("ignore_columns", "it is used only with source = \"file\"");
  }
  if (source == "random") t.forbid("number_density", "use packing_fraction or a [box]");
  // A file replaces the particles; a lattice or an insertion adds to those already there
  // (substrates, rigid-body members).
  const bool replaces = source == "file" || source == "arrays";
  const std::size_t first = replaces ? 0 : system.particles.n_local();
  if (source == "lattice") fill_lattice(t, box, system);
  if (source == "random") fill_random(t, box, system);
  if (source == "file") fill_from_file(t, box, input_dir, system);
  if (source == "arrays") {
    for (const char* key : {"count", "lattice", "number_density", "packing_fraction", "species",
                            "composition"})
      t.forbid(key, "source = \"arrays\" takes the particles from the arrays");
    apply_start_frame(t, box, "the particles arrays", *arrays, system);
  }
  // Initial spin: [particles] omega for every particle of the table, else the species' omega
  // (a file's omega column, when it has one, was read already).
  const auto omega = t.find<Vec3>("omega");
  ParticleData& p = system.particles;
  for (std::size_t i = first; i < p.n_local(); ++i)
    if (omega)
      p.omega[i] = *omega;
    else if (!replaces)
      p.omega[i] = system.species[p.species[i]].omega;
  if (omega)
    for (std::size_t i = first; i < p.n_local(); ++i)
      if (system.species[p.species[i]].frozen)
        t.fail("omega",
               fmt::format("{} would turn particles of species '{}', which is frozen",
                           t.key_path("omega"), system.species[p.species[i]].name),
               "a frozen species does not turn: set omega in the [[species]] of the others");
  auto kT = t.find<double>("temperature", Range::non_negative());
  if (!kT && !replaces) kT = 0.0;
  if (kT && assign_velocities)
    located(t.where("temperature"), [&] {
      if (*kT > 0)
        assign_maxwell_boltzmann(system.particles, *kT, system.seed, system.constrained_dof);
      else
        for (auto& v : system.particles.v) v = {};
    });
  t.finish();
  return kT;
}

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

std::unique_ptr<Integrator> read_integrator(const TomlTable& root, System& system,
                                            const DpdThermostats& dpd) {
  const TomlTable t = root.required_table("integrator");
  const std::string style = t.required_choice(
      "style",
      {"nve", "nve_sphere", "berendsen", "dpd_vv", "shardlow", "rigid_nve", "rigid_berendsen"});
  const bool rigid = style == "rigid_nve" || style == "rigid_berendsen";
  if (!system.bodies.empty() && !rigid)
    t.fail("style",
           fmt::format("{} = \"{}\" moves free particles only, but [[body]] made {} rigid bodies",
                       t.key_path("style"), style, system.bodies.size()),
           "use style = \"rigid_nve\" (NVE, or with a DPD thermostat pair) or "
           "\"rigid_berendsen\" (NVT)");
  if (!rigid) t.forbid("rotation_substeps", "it is used only with the rigid styles");
  for (int k = 0; k < system.species.size(); ++k)
    if (system.species[k].frozen && style != "nve_sphere")
      t.fail("style",
             fmt::format("species '{}' is frozen, which only {} = \"nve_sphere\" honours",
                         system.species[k].name, t.key_path("style")),
             "use style = \"nve_sphere\" (velocity Verlet with rotation, for granular runs)");
  system.dt = t.required<double>("dt", Range::positive());
  std::unique_ptr<Integrator> integrator;
  if (style != "berendsen" && style != "rigid_berendsen") {
    t.forbid("temperature", "it is used only with style = \"berendsen\" or \"rigid_berendsen\"");
    t.forbid("tau", "it is used only with style = \"berendsen\" or \"rigid_berendsen\"");
  }
  if (style != "dpd_vv") t.forbid("lambda", "it is used only with style = \"dpd_vv\"");
  if (style == "berendsen" || style == "rigid_berendsen") {
    if (!dpd.thermostats.empty())
      t.fail("style",
             fmt::format("{} = \"berendsen\" rescales velocities, but {} is a DPD thermostat: "
                         "DPD is the thermostat",
                         t.key_path("style"), dpd.pair_paths.front()),
             rigid ? "use style = \"rigid_nve\": with the DPD pair forces acting on the member "
                     "spheres it samples kT and conserves momentum"
                   : "use style = \"dpd_vv\" or \"shardlow\": the dissipative and random pair "
                     "forces hold the temperature at kT without breaking momentum conservation");
    const double kT = t.required<double>("temperature", Range::positive());
    const double tau = t.required<double>("tau", Range::positive());
    if (rigid)
      integrator = std::make_unique<RigidBerendsen>(
          kT, tau, t.optional<int>("rotation_substeps", 1, Range::closed(1, 1000)));
    else
      integrator = std::make_unique<Berendsen>(kT, tau);
  } else if (style == "rigid_nve") {
    integrator =
        std::make_unique<RigidNve>(t.optional<int>("rotation_substeps", 1, Range::closed(1, 1000)));
  } else if (style == "dpd_vv") {
    const double lambda = t.optional<double>("lambda", 0.65, Range::closed(0.0, 1.0));
    integrator = std::make_unique<GrootWarrenVerlet>(lambda);
  } else if (style == "shardlow") {
    if (dpd.thermostats.size() != 1)
      t.fail("style",
             dpd.thermostats.empty()
                 ? fmt::format("{} = \"shardlow\" integrates the DPD dissipative and random "
                               "forces, but no [[pair]] has them",
                               t.key_path("style"))
                 : fmt::format("{} = \"shardlow\" integrates one DPD thermostat, but {} "
                               "[[pair]] tables have one ({})",
                               t.key_path("style"), dpd.thermostats.size(),
                               fmt::join(dpd.pair_paths, ", ")),
             "give exactly one [[pair]] with style = \"dpd\" or \"dpd_thermostat\"");
    integrator = std::make_unique<ShardlowS1>(*dpd.thermostats.front());
  } else if (style == "nve_sphere") {
    integrator = std::make_unique<NveSphere>();
  } else {
    integrator = std::make_unique<VelocityVerlet>();
  }
  t.finish();
  return integrator;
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

// ---------------------------------------------------------------------------------------------
// [output], [analysis]

struct Outputs {
  fs::path directory;
  CheckpointPlan checkpoint;
  std::uint64_t progress_every = 1;
};

/// `rotating`: the particles turn (granular spheres, rigid bodies), so trajectories carry omega.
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

/// The start/every schedule of each analysis table present (defaults as their readers: start
/// 0, every 100), read again after the readers validated them.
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

namespace config_detail {

RadiusDistribution read_radius_distribution(const TomlTable& t, double species_radius) {
  const std::string kind =
      t.optional_choice("radius_distribution", "mono", {"mono", "bidisperse", "lognormal"});
  const double radius = t.optional<double>("radius", species_radius, Range::positive());
  if (kind != "bidisperse") {
    t.forbid("large_radius", "it is used only with radius_distribution = \"bidisperse\"");
    t.forbid("large_fraction", "it is used only with radius_distribution = \"bidisperse\"");
  }
  if (kind != "lognormal")
    t.forbid("lognormal_sigma", "it is used only with radius_distribution = \"lognormal\"");
  RadiusDistribution d;
  if (kind == "mono") {
    d = RadiusDistribution::mono(radius);
  } else if (kind == "bidisperse") {
    d = RadiusDistribution::bidisperse(radius,
                                       t.required<double>("large_radius", Range::positive()),
                                       t.required<double>("large_fraction", Range::closed(0, 1)));
  } else {
    d = RadiusDistribution::lognormal(radius,
                                      t.required<double>("lognormal_sigma", Range::positive()));
  }
  located(t.where("radius_distribution"), [&] { d.validate(); });
  return d;
}

}  // namespace config_detail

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
