#include "mesopart/simulation/config_granular.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/interactions/gravity.hpp"
#include "mesopart/particles/substrate.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/contact_laws.hpp"
#include "mesopart/simulation/observers/granular_observers.hpp"
#include "mesopart/simulation/run_bounds.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

using config_detail::output_path;

namespace {

namespace fs = std::filesystem;

int species_named(const TomlTable& t, std::string_view key, const std::string& name,
                  const SpeciesTable& species) {
  const int k = species.find(name);
  if (k < 0) {
    std::vector<std::string> names;
    for (const Species& s : species.all()) names.push_back("\"" + s.name + "\"");
    t.fail(key, fmt::format("{}: unknown species '{}'", t.key_path(key), name),
           fmt::format("the [[species]] are {}", fmt::join(names, ", ")));
  }
  return k;
}

/// The material keys shared by [[granular.material]] and [[wall]].
GranularMaterial read_material(const TomlTable& t) {
  GranularMaterial m;
  m.young = t.required<double>("young", Range::positive());
  m.poisson = t.optional<double>("poisson", 0.3, Range::open(-1.0, 0.5));
  m.restitution = t.optional<double>("restitution", 1.0, Range::open_closed(0.0, 1.0));
  m.mu_s = t.optional<double>("mu_s", 0.0, Range::non_negative());
  m.mu_k = t.optional<double>("mu_k", m.mu_s, Range::non_negative());
  if (m.mu_k > m.mu_s)
    t.fail("mu_k", fmt::format("{} = {} exceeds mu_s = {}", t.key_path("mu_k"), m.mu_k, m.mu_s),
           "kinetic friction cannot exceed static friction");
  m.hkk_a = t.optional<double>("hkk_a", 0.0, Range::non_negative());
  return m;
}

}  // namespace

void add_substrates(const TomlTable& root, System& system) {
  for (const TomlTable& t : root.tables("substrate")) {
    const std::string name = t.required<std::string>("species");
    const int k = species_named(t, "species", name, system.species);
    const Species& s = system.species[k];
    if (!s.frozen)
      t.fail("species",
             fmt::format("{} = \"{}\": a substrate is made of fixed spheres, but species '{}' "
                         "is not frozen",
                         t.key_path("species"), name, name),
             fmt::format("set frozen = true in the [[species]] table of '{}'", name));
    SheetOptions o;
    o.species = k;
    o.radius = t.optional<double>("radius", s.radius, Range::positive());
    o.mass = s.mass;
    o.z = t.required<double>("z");
    o.spacing = t.optional<double>("spacing", 0.0, Range::non_negative());
    const std::string lattice = t.optional_choice("lattice", "hexagonal", {"hexagonal", "square"});
    o.lattice = lattice == "square" ? SheetOptions::Lattice::square
                                    : SheetOptions::Lattice::hexagonal;
    if (const std::optional<double> bytes = available_memory_bytes())
      o.max_spheres = *bytes / memory_estimate::particles(1.0);
    try {
      add_substrate_sheet(system, o);
    } catch (const Error& e) {
      throw Error(e.message(), t.where(), e.hint());
    }
    t.finish();
  }
}

GranularParts read_granular(const TomlTable& root, const System& system,
                            std::vector<std::unique_ptr<Interaction>>& out) {
  GranularParts parts;
  const TomlTable g = root.table("gravity");
  if (g.present()) {
    parts.gravity = g.required<Vec3>("g");
    out.push_back(std::make_unique<Gravity>(parts.gravity));
    g.finish();
  }
  const TomlTable t = root.table("granular");
  const std::vector<TomlTable> walls = root.tables("wall");
  if (!t.present()) {
    if (!walls.empty())
      walls.front().fail("name", "[[wall]] needs the contact law of a [granular] table",
                         "add [granular] with normal = \"hertz\" (or hooke, hkk) and a "
                         "[[granular.material]] per species");
    return parts;
  }
  ContactSettings settings;
  // The laws and their keys from contact_laws' rows; a key of another law is refused.
  std::vector<std::string> normal_names, tangential_names;
  for (const NormalLawRow& r : normal_laws()) normal_names.push_back(r.name);
  for (const TangentialLawRow& r : tangential_laws()) tangential_names.push_back(r.name);
  const std::string normal_name = t.optional_choice("normal", "hertz", normal_names);
  const NormalLawRow& normal = *std::find_if(normal_laws().begin(), normal_laws().end(),
                                             [&](const NormalLawRow& r) { return r.name == normal_name; });
  const std::string tangential_name =
      t.optional_choice("tangential", normal.default_tangential, tangential_names);
  const TangentialLawRow& tangential =
      *std::find_if(tangential_laws().begin(), tangential_laws().end(),
                    [&](const TangentialLawRow& r) { return r.name == tangential_name; });
  settings.normal = normal.model;
  settings.tangential = tangential.model;
  const auto reads = [](const std::vector<StyleKey>& keys, const std::string& name) {
    return std::any_of(keys.begin(), keys.end(), [&](const StyleKey& k) { return k.name == name; });
  };
  for (const NormalLawRow& other : normal_laws())
    for (const StyleKey& k : other.keys)
      if (!reads(normal.keys, k.name))
        t.forbid(k.name, fmt::format("it is used only with normal = \"{}\" (the {} law takes {})",
                                     other.name, normal.name,
                                     normal.model == NormalModel::hooke
                                         ? "its own keys"
                                         : "its stiffness from young and poisson"));
  for (const TangentialLawRow& other : tangential_laws())
    for (const StyleKey& k : other.keys)
      if (!reads(tangential.keys, k.name))
        t.forbid(k.name, fmt::format("it is used only with tangential = \"{}\"", other.name));
  const auto normal_values = read_style_keys(t, normal.keys);
  const auto tangential_values = read_style_keys(t, tangential.keys);
  if (const auto kn = normal_values.find("kn"); kn != normal_values.end()) settings.kn = kn->second;
  if (const auto kt = tangential_values.find("kt_over_kn"); kt != tangential_values.end())
    settings.kt_over_kn = kt->second;
  settings.tangential_damping = t.optional<bool>("tangential_damping", true);
  settings.limit_damping = t.optional<bool>("limit_damping", true);

  const int ns = system.species.size();
  std::vector<GranularMaterial> materials(static_cast<std::size_t>(ns));
  std::vector<std::string> material_where(static_cast<std::size_t>(ns));
  for (const TomlTable& m : t.tables("material")) {
    const auto names = m.required<std::vector<std::string>>("species");
    const GranularMaterial mat = read_material(m);
    for (const std::string& name : names) {
      const int k = species_named(m, "species", name, system.species);
      if (!material_where[static_cast<std::size_t>(k)].empty())
        m.fail("species", fmt::format("species '{}' has a second [[granular.material]] (the "
                                      "first at {})",
                                      name, material_where[static_cast<std::size_t>(k)]));
      materials[static_cast<std::size_t>(k)] = mat;
      material_where[static_cast<std::size_t>(k)] = m.where("species");
    }
    m.finish();
  }
  std::vector<bool> frozen(static_cast<std::size_t>(ns));
  for (int k = 0; k < ns; ++k) {
    frozen[static_cast<std::size_t>(k)] = system.species[k].frozen;
    if (material_where[static_cast<std::size_t>(k)].empty())
      t.fail("material",
             fmt::format("species '{}' has no [[granular.material]]: every species needs "
                         "young, poisson, restitution and friction",
                         system.species[k].name),
             fmt::format("add\n  [[granular.material]]\n  species = [\"{}\"]\n  young = 3e9",
                         system.species[k].name));
  }
  auto pair = std::make_unique<GranularPair>(settings, materials, frozen);
  parts.pair = pair.get();
  out.push_back(std::move(pair));

  std::vector<WallSpec> specs;
  for (const TomlTable& w : walls) {
    WallSpec s;
    s.name = w.optional<std::string>("name", "");  // empty: Walls names it "wall_<index>"
    s.point = w.required<Vec3>("point");
    s.normal = w.required<Vec3>("normal");
    if (norm2(s.normal) == 0.0)
      w.fail("normal", fmt::format("{} is the zero vector", w.key_path("normal")),
             "give the direction into the region the particles live in, e.g. [0, 0, 1]");
    s.velocity = w.optional<Vec3>("velocity", Vec3{});
    s.start_time = w.optional<double>("start_time", 0.0, Range::non_negative());
    s.material = read_material(w);
    specs.push_back(s);
    w.finish();
  }
  if (!specs.empty()) {
    auto wall_set = std::make_unique<Walls>(settings, materials, frozen, specs);
    parts.walls = wall_set.get();
    out.push_back(std::move(wall_set));
  }
  t.finish();
  return parts;
}

void read_walls_output(const TomlTable& w, const ObserverRow& row, ObserverContext& c) {
  const GranularParts& parts = *c.granular;
  if (!parts.walls) w.fail("every", "[output.walls] needs at least one [[wall]]");
  const auto every = read_key<std::uint64_t>(w, row.key("every"));
  const std::string file = read_key<std::string>(w, row.key("file"));
  if (every > 0)
    c.sim.add_observer(std::make_unique<WallWriter>(output_path(c.directory, file), every, c.append,
                                                    *parts.walls));
  w.finish();
}

void read_substrates_output(const TomlTable& s, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  std::vector<int> frozen;
  for (int k = 0; k < sim.system().species.size(); ++k)
    if (sim.system().species[k].frozen) frozen.push_back(k);
  if (frozen.empty()) s.fail("every", "[output.substrates] needs a frozen species");
  const auto every = read_key<std::uint64_t>(s, row.key("every"));
  const std::string file = read_key<std::string>(s, row.key("file"));
  if (every > 0)
    sim.add_observer(std::make_unique<SubstrateWriter>(output_path(c.directory, file), every,
                                                       c.append, frozen, c.granular->gravity));
  s.finish();
}

void read_contacts_output(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  const GranularParts& parts = *c.granular;
  if (!parts.pair) t.fail("every", "[output.contacts] needs a [granular] contact law");
  const auto every = read_key<std::uint64_t>(t, row.key("every"));
  const std::string file = read_key<std::string>(t, row.key("file"));
  if (every > 0)
    c.sim.add_observer(std::make_unique<ContactWriter>(output_path(c.directory, file), every,
                                                       c.append, parts.pair, parts.walls));
  t.finish();
}

void read_granular_stats(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  const System& system = c.sim.system();
  const fs::path& dir = c.directory;
  const auto every = read_key<std::uint64_t>(t, row.key("every"));
  const std::string file = read_key<std::string>(t, row.key("file"));
  const std::string histogram = read_key<std::string>(t, row.key("histogram_file"));
  PackingOptions packing;
  CoordinationOptions coordination;
  const auto lo = find_key<Vec3>(t, row.key("region_lo"));
  const auto hi = find_key<Vec3>(t, row.key("region_hi"));
  if (lo.has_value() != hi.has_value())
    t.fail(lo ? "region_lo" : "region_hi",
           fmt::format("{} and {} go together", t.key_path("region_lo"), t.key_path("region_hi")));
  if (lo) {
    for (int d = 0; d < 3; ++d)
      if (!((*hi)[d] > (*lo)[d]))
        t.fail("region_hi", fmt::format("{} must exceed {} on every axis", t.key_path("region_hi"),
                                        t.key_path("region_lo")));
    packing.region = std::make_pair(*lo, *hi);
    coordination.region = std::make_pair(*lo, *hi);
  }
  // Frozen species (substrates) are neither counted nor counted as partners.
  const int ns = system.species.size();
  packing.count_species.assign(static_cast<std::size_t>(ns), true);
  coordination.count_species.assign(static_cast<std::size_t>(ns), true);
  coordination.exclude_partner_species.assign(static_cast<std::size_t>(ns), false);
  for (int k = 0; k < ns; ++k)
    if (system.species[k].frozen) {
      packing.count_species[static_cast<std::size_t>(k)] = false;
      coordination.count_species[static_cast<std::size_t>(k)] = false;
      coordination.exclude_partner_species[static_cast<std::size_t>(k)] = true;
    }
  coordination.rattler_threshold = read_key<int>(t, row.key("rattler_threshold"));
  coordination.contact_tolerance = read_key<double>(t, row.key("contact_tolerance"));
  c.sim.add_observer(std::make_unique<GranularStatsWriter>(
      output_path(dir, file), histogram.empty() ? std::string{} : output_path(dir, histogram),
      every, c.append, packing, coordination, c.granular->walls));
  t.finish();
}

}  // namespace mesopart
