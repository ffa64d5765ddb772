// [[species]], [box] and [particles] of the TOML builder: the species table, the box, and the
// particles from a lattice, a random insertion, a file (extxyz, LAMMPS data, DL_POLY CONFIG)
// or the Python API's arrays.
#include "mesopart/simulation/config_particles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <deque>
#include <filesystem>
#include <numbers>
#include <optional>

#include "mesopart/core/error.hpp"
#include "mesopart/io/dlpoly_config.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/lammps_data.hpp"
#include "mesopart/particles/elements.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/velocities.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/run_bounds.hpp"

namespace mesopart::config_detail {

namespace fs = std::filesystem;

namespace {

/// Densest sphere packing (fcc/hcp), pi / sqrt(18): a lattice packing fraction must stay below.
constexpr double kMaxLatticePackingFraction = 0.74;
/// Random sequential insertion jams near 0.38; 0.5 is refused up front as hopeless.
constexpr double kMaxRandomPackingFraction = 0.5;
/// The most tries [particles] max_attempts may give one sphere before insertion gives up.
constexpr double kMaxInsertionAttempts = 1e8;
double sphere_volume_factor() {
  return 4.0 / 3.0 * std::numbers::pi;
}

}  // namespace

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
                                     const Frame* arrays, bool assign_velocities) {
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

}  // namespace mesopart::config_detail
