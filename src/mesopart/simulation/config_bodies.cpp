#include "mesopart/simulation/config_bodies.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/run_bounds.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mesopart/bodies/body_placement.hpp"
#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/bodies/shape.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_generation.hpp"
#include "mesopart/io/sphere_file.hpp"

namespace mesopart {

namespace {

using config_detail::located;

namespace fs = std::filesystem;

/// Mass from `mass` or `density` (times the body volume `volume`); default unit density.
std::optional<double> read_mass(const TomlTable& t) {
  const auto mass = t.find<double>("mass", Range::positive());
  if (mass && t.has("density"))
    t.fail("density", fmt::format("give either {} or {}, not both", t.key_path("mass"),
                                  t.key_path("density")));
  return mass;
}

double density_of(const TomlTable& t) {
  return t.optional<double>("density", 1.0, Range::positive());
}

Shape read_shape(const TomlTable& t, const fs::path& input_dir) {
  const std::string kind = t.required_choice("shape", {"cube", "rod", "sphere", "file"});
  auto only = [&](const char* key, const char* shape) {
    if (kind != shape) t.forbid(key, fmt::format("it is used only with shape = \"{}\"", shape));
  };
  for (const char* key : {"spheres_per_edge", "edge", "volume_rule"}) only(key, "cube");
  for (const char* key : {"spheres", "diameter", "overlap"}) only(key, "rod");
  only("radius", "sphere");
  for (const char* key : {"file", "inertia"}) only(key, "file");
  const std::optional<double> mass = read_mass(t);
  if (kind == "cube") {
    const int n = t.required<int>("spheres_per_edge", Range::closed(1, 12));
    const double edge = t.optional<double>("edge", 1.0, Range::positive());
    const std::string rule =
        t.optional_choice("volume_rule", "excluded_volume", {"excluded_volume", "exact_union"});
    const double m = mass ? *mass : density_of(t) * edge * edge * edge;
    return located(t.where("spheres_per_edge"), [&] {
      return cube_of_spheres(
          n, edge, m,
          rule == "exact_union" ? CubeVolumeRule::exact_union : CubeVolumeRule::excluded_volume);
    });
  }
  if (kind == "rod") {
    const int n = t.required<int>("spheres", Range::closed(1, 10000));
    const double diameter = t.optional<double>("diameter", 1.0, Range::positive());
    const double overlap = t.optional<double>("overlap", 0.0, Range{0.0, 1.0, true, false});
    if (mass)
      return located(t.where("spheres"),
                     [&] { return rod_of_spheres(n, diameter, overlap, *mass); });
    // Unit density: the union volume decides the mass (built once at unit mass to learn it).
    const double density = density_of(t);
    return located(t.where("spheres"), [&] {
      const Shape unit = rod_of_spheres(n, diameter, overlap, 1.0);
      return rod_of_spheres(n, diameter, overlap, density * unit.volume);
    });
  }
  if (kind == "sphere") {
    const double radius = t.optional<double>("radius", 0.5, Range::positive());
    const double m = mass ? *mass : density_of(t) * 4.0 / 3.0 * M_PI * radius * radius * radius;
    return single_sphere(radius, m);
  }
  const std::string file = t.required<std::string>("file");
  const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : input_dir / file;
  std::optional<Mat3> inertia;
  if (const auto values = t.find<std::vector<double>>("inertia")) {
    if (values->size() != 6)
      t.fail("inertia", fmt::format("{} has {} numbers; give 6: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] "
                                    "about the centre of mass, in the file's frame",
                                    t.key_path("inertia"), values->size()));
    const auto& v = *values;
    inertia = Mat3{{v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]}};
  }
  const double density = mass ? 1.0 : density_of(t);
  Shape shape = located(t.where("file"), [&] {
    return shape_from_spheres(read_sphere_file(path.string()), mass, inertia, density);
  });
  shape.name = fs::path(file).stem().string();
  return shape;
}

/// The rotation taking the body z axis onto `axis` (the shortest one).
Quat rotation_from_z(const Vec3& axis) {
  const Vec3 u = axis / norm(axis);
  const Vec3 z{0, 0, 1};
  const double c = dot(z, u);
  if (c > 1.0 - 1e-15) return Quat::identity();
  if (c < -1.0 + 1e-15) return from_axis_angle({1, 0, 0}, M_PI);
  return from_axis_angle(cross(z, u), std::acos(c));
}

struct BodyTable {
  Shape shape;
  int species = 0;
  std::size_t count = 0;
  std::string name;
};

/// placement = "random": rods placed one by one at random, each kept only where it overlaps no
/// rod already placed (fibres/fibre_generation.hpp overlap_free_fibres, the spherocylinder that
/// wraps each rod's spheres), with axes aligned, isotropic or Maier-Saupe of order `s2`.
void add_rods_at_random(const TomlTable& t, const BodyTable& b, int type,
                        const std::string& orientation, const Vec3& axis,
                        const BodyLatticeOptions& options, System& system, std::size_t tables) {
  if (tables != 1)
    t.fail("placement",
           fmt::format("{} = \"random\" needs the only [[body]] table ({} are given)",
                       t.key_path("placement"), tables),
           "place the other bodies on lattices, or give one body table");
  double radius = b.shape.spheres.empty() ? 0.0 : b.shape.spheres.front().radius;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const ShapeSphere& sphere : b.shape.spheres) {
    if (std::hypot(sphere.offset.x, sphere.offset.y) > 1e-9 * b.shape.reference_length ||
        std::abs(sphere.radius - radius) > 1e-12 * radius)
      t.fail("placement",
             fmt::format("{} = \"random\" places rods (spheres of one size on the body z axis); "
                         "this shape is not one",
                         t.key_path("placement")),
             "use shape = \"rod\", or placement = \"lattice\"");
    lo = std::min(lo, sphere.offset.z);
    hi = std::max(hi, sphere.offset.z);
  }
  FibreRecipe recipe;
  recipe.diameter = 2.0 * radius;
  recipe.lengths = LengthDistribution::fixed(hi - lo + 2.0 * radius);
  if (orientation == "aligned") {
    recipe.orientations = OrientationDistribution::aligned(axis);
  } else if (orientation == "random") {
    recipe.orientations = OrientationDistribution::isotropic();
  } else {
    const double s2 = t.required<double>("s2", Range{-0.5, 1.0, false, false});
    recipe.orientations = OrientationDistribution::maier_saupe(s2, axis);
  }
  // A region is a bounded box: the rods lie wholly inside it. Otherwise the system's box.
  const bool region = t.has("region_lo") || t.has("region_hi");
  const Box where = region ? Box(options.region_lo, options.region_hi, {false, false, false})
                           : system.box;
  OverlapFreeOptions insertion;
  insertion.max_attempts_per_fibre =
      t.optional<std::uint64_t>("max_attempts", insertion.max_attempts_per_fibre,
                                Range::closed(1, 1e9));
  const FibreSet rods = located(t.where("placement"), [&] {
    return overlap_free_fibres(where, recipe, FibreAmount::of_count(b.count), system.seed, 0,
                               insertion);
  });
  for (std::size_t k = 0; k < rods.size(); ++k)
    add_body(system, b.shape, type, b.species, rods.centre[k], rotation_from_z(rods.axis[k]), {}, {},
             system.particles.next_tag());
}

}  // namespace

BodyParts add_bodies(const TomlTable& root, const std::optional<Box>& box,
                     const std::array<bool, 3>& periodic, const fs::path& input_dir,
                     System& system) {
  BodyParts parts;
  const std::vector<TomlTable> tables = root.tables("body");
  if (tables.empty()) return parts;
  parts.any = true;
  // Shapes first: the box may follow from their volumes.
  std::vector<BodyTable> bodies;
  double total_volume = 0.0;
  for (const TomlTable& t : tables) {
    BodyTable b;
    b.shape = read_shape(t, input_dir);
    b.count = t.required<std::uint64_t>("count", Range::positive());
    const std::string species = t.required<std::string>("species");
    b.species = -1;
    for (int k = 0; k < system.species.size(); ++k)
      if (system.species[k].name == species) b.species = k;
    if (b.species < 0)
      t.fail("species",
             fmt::format("{} = \"{}\" is not a [[species]] name", t.key_path("species"), species));
    b.name = t.optional<std::string>("name", b.shape.name);
    total_volume += static_cast<double>(b.count) * b.shape.volume;
    bodies.push_back(std::move(b));
  }
  // Before any body exists: every table's bodies with their member spheres must fit in
  // memory and in the 32-bit particle indices (refused at the table that overflows).
  double bytes = 0.0, members = 0.0;
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const auto n = static_cast<double>(bodies[k].count);
    const auto spheres = static_cast<double>(bodies[k].shape.spheres.size());
    bytes += memory_estimate::bodies(n, spheres);
    members += n * spheres;
    require_indexable(tables[k], "count", members);
    require_memory(tables[k], "count", n, bytes,
                   fmt::format("{:.4g} rigid bodies of {:.0f} spheres each{}", n, spheres,
                               k > 0 ? " with the bodies of the tables before" : ""));
  }
  for (std::size_t k = 1; k < tables.size(); ++k)
    tables[k].forbid("packing_fraction",
                     "only the first [[body]] table may give it (it counts all bodies)");
  if (const auto phi = tables[0].find<double>("packing_fraction", Range::open_closed(0.0, 1.0))) {
    if (box)
      tables[0].fail("packing_fraction",
                     fmt::format("{} sets the box size, but [box] gives one too",
                                 tables[0].key_path("packing_fraction")),
                     "drop one of them");
    if (!(total_volume > 0))
      tables[0].fail("packing_fraction",
                     "the bodies have no volume (point sites), so a packing fraction cannot size "
                     "the box",
                     "give [box] lengths instead");
    const double length = std::cbrt(total_volume / *phi);
    system.box = Box({0, 0, 0}, {length, length, length}, periodic);
    parts.made_box = true;
  } else if (!box) {
    tables[0].fail("packing_fraction",
                   "[[body]] needs a box: give [box] lengths (or lo and hi), or packing_fraction "
                   "in the first [[body]] table");
  } else {
    system.box = *box;
  }

  for (std::size_t k = 0; k < tables.size(); ++k) {
    const TomlTable& t = tables[k];
    const BodyTable& b = bodies[k];
    BodyLatticeOptions options;
    options.count = b.count;
    options.region_lo = t.optional<Vec3>("region_lo", system.box.lo());
    options.region_hi = t.optional<Vec3>("region_hi", system.box.hi());
    for (int d = 0; d < 3; ++d)
      if (!(options.region_hi[d] > options.region_lo[d]) ||
          options.region_lo[d] < system.box.lo()[d] || options.region_hi[d] > system.box.hi()[d])
        t.fail(t.has("region_hi") ? "region_hi" : "region_lo",
               fmt::format("the region [{}, {}) along {} must be non-empty and inside the box "
                           "[{}, {})",
                           options.region_lo[d], options.region_hi[d], "xyz"[d], system.box.lo()[d],
                           system.box.hi()[d]));
    const std::string placement = t.optional_choice("placement", "lattice", {"lattice", "random"});
    const std::string orientation = t.optional_choice(
        "orientation", "aligned",
        placement == "random" ? std::vector<std::string>{"aligned", "random", "maier_saupe"}
                              : std::vector<std::string>{"aligned", "random"});
    if (orientation == "random")
      t.forbid("axis", "it is the common axis (aligned) or the director (maier_saupe)");
    if (placement != "random") t.forbid("max_attempts", "it is used only with placement = \"random\"");
    if (orientation != "maier_saupe")
      t.forbid("s2", "it is used only with orientation = \"maier_saupe\"");
    const Vec3 axis = t.optional<Vec3>("axis", {0, 0, 1});
    if (!(norm(axis) > 0))
      t.fail("axis", fmt::format("{} must not be the zero vector", t.key_path("axis")));
    if (orientation == "random") {
      options.orientation = BodyOrientation::random;
    } else {
      options.alignment = rotation_from_z(axis);
    }
    options.seed = system.seed;
    const auto kT = t.find<double>("temperature", Range::non_negative());
    if (kT) {
      if (parts.kT && *parts.kT != *kT)
        t.fail("temperature",
               fmt::format("{} = {} differs from the temperature {} of an earlier [[body]]: "
                           "velocities are drawn once, for all bodies and particles",
                           t.key_path("temperature"), *kT, *parts.kT));
      parts.kT = kT;
    }
    const int type = add_body_type(system.bodies, b.name, b.shape.reference_length);
    if (placement == "lattice") {
      located(t.where("count"),
              [&] { return add_bodies_on_lattice(system, b.shape, type, b.species, options); });
    } else {
      add_rods_at_random(t, b, type, orientation, axis, options, system, tables.size());
    }
    t.finish();
  }
  return parts;
}

}  // namespace mesopart
