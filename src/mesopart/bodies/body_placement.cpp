#include "mesopart/bodies/body_placement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"

namespace mesopart {

namespace {

/// Extent (max - min) of the body along each space axis, for orientation q.
Vec3 oriented_extent(const Shape& shape, const Quat& q) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const ShapeSphere& s : shape.spheres) {
    const Vec3 c = rotate(q, s.offset);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d] - s.radius);
      hi[d] = std::max(hi[d], c[d] + s.radius);
    }
  }
  return hi - lo;
}

Vec3 lattice_extent(const Shape& shape, const BodyLatticeOptions& options) {
  if (options.orientation == BodyOrientation::aligned)
    return oriented_extent(shape, normalised(options.alignment));
  double reach = 0.0;
  for (const ShapeSphere& s : shape.spheres) reach = std::max(reach, norm(s.offset) + s.radius);
  return {2 * reach, 2 * reach, 2 * reach};
}

}  // namespace

std::array<int, 3> body_lattice_cells(const Shape& shape, const BodyLatticeOptions& options) {
  const Vec3 size = options.region_hi - options.region_lo;
  const Vec3 extent = lattice_extent(shape, options);
  const auto count = static_cast<long>(std::max<std::size_t>(options.count, 1));
  // At most this many cells fit along each axis without the bodies overlapping: more bodies
  // than the product cannot be placed, and no lattice with more cells on an axis can win
  // (its room is below 1, and a lattice with room >= 1 exists), so the search stops there.
  std::array<long, 3> fit{};
  double capacity = 1.0;
  for (int d = 0; d < 3; ++d) {
    const double cells = extent[d] > 0 ? std::floor(size[d] / extent[d]) : HUGE_VAL;
    fit[static_cast<std::size_t>(d)] =
        static_cast<long>(std::clamp(cells, 1.0, static_cast<double>(count)));
    capacity *= std::max(cells, 0.0);
  }
  if (static_cast<double>(count) > capacity)
    throw Error(fmt::format("{} bodies of shape '{}' do not fit in the region: a lattice holds at "
                            "most {:.0f} x {:.0f} x {:.0f} = {:.0f} of them (the region is "
                            "{:.4g} x {:.4g} x {:.4g}, the body {:.4g} x {:.4g} x {:.4g}{})",
                            options.count, shape.name, std::floor(size.x / extent.x),
                            std::floor(size.y / extent.y), std::floor(size.z / extent.z), capacity,
                            size.x, size.y, size.z, extent.x, extent.y, extent.z,
                            options.orientation == BodyOrientation::random
                                ? ", its bounding sphere: random orientations"
                                : ""),
                "body.count",
                fmt::format("use at most {:.0f} bodies, a larger box (lower packing fraction) or "
                            "aligned orientations",
                            capacity));
  std::array<int, 3> best{1, 1, static_cast<int>(count)};
  double best_room = -1.0;
  // Every (nx, ny) with nx * ny <= count (within the fitting cells) and the smallest nz
  // completing it: O(count log count) tries at most.
  for (long nx = 1; nx <= std::min(count, fit[0]); ++nx)
    for (long ny = 1; ny <= fit[1] && nx * ny <= count; ++ny) {
      const long nz = (count + nx * ny - 1) / (nx * ny);
      const std::array<long, 3> n{nx, ny, nz};
      double room = HUGE_VAL;
      for (int d = 0; d < 3; ++d) {
        const double cell = size[d] / static_cast<double>(n[static_cast<std::size_t>(d)]);
        room = std::min(room, extent[d] > 0 ? cell / extent[d] : HUGE_VAL);
      }
      // Prefer more room; among equals (e.g. spheres) the fewest sites (a complete lattice).
      if (room > best_room * (1 + 1e-12)) {
        best_room = room;
        best = {static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz)};
      }
    }
  return best;
}

Quat random_orientation(std::uint64_t seed, std::uint64_t index) {
  CounterRng rng(seed, StreamId::body_orientation, 0, index);
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double two_pi = 2.0 * std::numbers::pi;
  return normalised(Quat{a * std::sin(two_pi * u2), a * std::cos(two_pi * u2),
                         b * std::sin(two_pi * u3), b * std::cos(two_pi * u3)});
}

std::size_t add_bodies_on_lattice(System& system, const Shape& shape, int type, int species,
                                  const BodyLatticeOptions& options) {
  if (options.count == 0) return system.bodies.size();
  const Vec3 size = options.region_hi - options.region_lo;
  for (int d = 0; d < 3; ++d)
    if (!(size[d] > 0))
      throw Error(fmt::format("the region for bodies of shape '{}' has length {} along {}",
                              shape.name, size[d], "xyz"[d]),
                  "body.region");
  const std::array<int, 3> n = body_lattice_cells(shape, options);
  const Vec3 extent = lattice_extent(shape, options);
  for (int d = 0; d < 3; ++d) {
    const double cell = size[d] / n[static_cast<std::size_t>(d)];
    if (cell < extent[d])
      throw Error(
          fmt::format("{} bodies of shape '{}' do not fit: on the best lattice ({} x {} "
                      "x {}) the spacing along {} is {:.4g}, less than the body's "
                      "extent {:.4g}{}",
                      options.count, shape.name, n[0], n[1], n[2], "xyz"[d], cell, extent[d],
                      options.orientation == BodyOrientation::random
                          ? " (random orientations need the bounding-sphere diameter)"
                          : ""),
          "body.count",
          "use fewer bodies, a larger box (lower packing fraction) or aligned "
          "orientations, and compress during the run");
  }
  const std::size_t first = system.bodies.size();
  std::int64_t tag = system.particles.next_tag();
  const Vec3 cell{size.x / n[0], size.y / n[1], size.z / n[2]};
  for (std::size_t k = 0; k < options.count; ++k) {
    const std::size_t ix = k % static_cast<std::size_t>(n[0]);
    const std::size_t iy = (k / static_cast<std::size_t>(n[0])) % static_cast<std::size_t>(n[1]);
    const std::size_t iz = k / static_cast<std::size_t>(n[0] * n[1]);
    const Vec3 com = options.region_lo + Vec3{(static_cast<double>(ix) + 0.5) * cell.x,
                                              (static_cast<double>(iy) + 0.5) * cell.y,
                                              (static_cast<double>(iz) + 0.5) * cell.z};
    const std::size_t index = system.bodies.size();
    const Quat q = options.orientation == BodyOrientation::random
                       ? random_orientation(options.seed, index)
                       : normalised(options.alignment);
    add_body(system, shape, type, species, com, q, {}, {}, tag);
    tag += static_cast<std::int64_t>(shape.spheres.size());
  }
  return first;
}

void assign_unit_velocities(System& system, double kT, std::uint64_t seed) {
  if (!(kT >= 0)) throw Error(fmt::format("temperature {} must be >= 0", kT), "temperature");
  ParticleData& p = system.particles;
  BodyData& bodies = system.bodies;
  // Draws keyed by tag (free particles) and body index: independent of array order.
  double total_mass = 0.0;
  Vec3 total_momentum;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (p.body[i] >= 0) continue;
    CounterRng rng(seed, StreamId::initial_velocities, 0, static_cast<std::uint64_t>(p.tag[i]));
    const double s = std::sqrt(kT / p.mass[i]);
    p.v[i] = Vec3{rng.normal(), rng.normal(), rng.normal()} * s;
    total_mass += p.mass[i];
    total_momentum += p.v[i] * p.mass[i];
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    CounterRng rng(seed, StreamId::body_velocities, 0, b);
    const double m = bodies.mass[b];
    bodies.momentum[b] = Vec3{rng.normal(), rng.normal(), rng.normal()} * std::sqrt(kT * m);
    Vec3 l_body;
    for (int a = 0; a < 3; ++a)
      l_body[a] = rng.normal() * std::sqrt(kT * bodies.principal_moments[b][a]);
    bodies.angular_moment[b] =
        rotor_state_from_body_angular_momentum(bodies.orientation[b], l_body).p;
    total_mass += m;
    total_momentum += bodies.momentum[b];
  }
  const Vec3 drift = total_mass > 0 ? total_momentum / total_mass : Vec3{};
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.body[i] < 0) p.v[i] -= drift;
  for (std::size_t b = 0; b < bodies.size(); ++b) bodies.momentum[b] -= drift * bodies.mass[b];
  // Exactly kT in each kind of degree of freedom.
  const UnitKinetics k = unit_kinetics(system);
  const double st = k.translational > 0 ? std::sqrt(kT / k.translational_temperature()) : 0.0;
  const double sr = k.rotational > 0 ? std::sqrt(kT / k.rotational_temperature()) : 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.body[i] < 0) p.v[i] *= st;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bodies.momentum[b] *= st;
    bodies.angular_moment[b] *= sr;
  }
  place_member_velocities(system);
}

}  // namespace mesopart
