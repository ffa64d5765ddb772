// Random sequential insertion of non-overlapping spheres into a System: mono, bidisperse or
// lognormal radii, optionally inside a sub-region, reproducible from a seed. A cell grid
// keeps each attempt O(1), so 10^5 spheres at packing fraction 0.3 take a fraction of a
// second. Random insertion jams near phi ~ 0.38; denser packings need a lattice or compression.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mesopart/core/random.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Sphere radii to insert. Build one with the named constructors.
struct RadiusDistribution {
  enum class Kind { mono, bidisperse, lognormal };
  Kind kind = Kind::mono;
  double radius = 0.5;          ///< mono: the radius; bidisperse: the small one; lognormal: median
  double large_radius = 0.0;    ///< bidisperse: the second radius
  double large_fraction = 0.0;  ///< bidisperse: number fraction of spheres with large_radius
  double sigma = 0.0;           ///< lognormal: standard deviation of ln(r)

  static RadiusDistribution mono(double radius);
  /// Exactly round(large_fraction * count) of the spheres get large_radius.
  static RadiusDistribution bidisperse(double small_radius, double large_radius,
                                       double large_fraction);
  /// ln(r) normal with mean ln(median) and standard deviation sigma.
  static RadiusDistribution lognormal(double median, double sigma);

  /// Throws Error when a parameter is out of range.
  void validate() const;
  /// Mean of r^3 (for the volume a number of spheres fills): lognormal median^3 exp(9 sigma^2/2).
  double mean_radius_cubed() const;
  /// Radii of a batch of `count` spheres; radius k (lognormal) comes from
  /// CounterRng(seed, StreamId::random_insertion, k, 1, salt).
  std::vector<double> sample(std::size_t count, std::uint64_t seed, std::uint64_t salt) const;
};

/// Mass of an inserted sphere: a fixed value, or a mass density times (4/3) pi r^3.
struct ParticleMass {
  double value = 1.0;
  bool per_volume = false;
  static ParticleMass fixed(double mass) { return {mass, false}; }
  static ParticleMass from_density(double mass_density) { return {mass_density, true}; }
  double of_radius(double radius) const;
};

/// An axis-aligned sub-region of the box; inserted spheres lie wholly inside it.
struct InsertionRegion {
  Vec3 lo, hi;
};

struct InsertionOptions {
  /// Where to insert; default the whole box.
  std::optional<InsertionRegion> region;
  /// Consecutive failed attempts for one sphere before insertion gives up with an Error.
  std::size_t max_attempts_per_sphere = 10000;
  /// Insert the largest spheres first (reaches a higher packing for polydisperse radii).
  bool largest_first = true;
};

/// Inserts `count` spheres of species `species` at random, with zero velocity, none
/// overlapping another or any particle already present (|r_ij| >= r_i + r_j, minimum image on
/// periodic axes). A sphere lies inside the region: on a bounded axis, and on a periodic one
/// that the region does not span, its centre is at least r from the region's faces.
/// Randomness: CounterRng(seed, StreamId::random_insertion, attempt, 0, first_tag) for
/// positions (attempt counts all tries of this call) and (seed, random_insertion, k, 1,
/// first_tag) for the radius of sphere k, where first_tag = system.particles.next_tag() —
/// the same seed on the same System gives the same spheres, and a second call into the same
/// System draws different ones. Tags continue from first_tag in insertion order. On failure
/// (too dense, sphere larger than the region) it throws Error and adds nothing.
void insert_random(System& system, std::size_t count, const RadiusDistribution& radii, int species,
                   const ParticleMass& mass, std::uint64_t seed,
                   const InsertionOptions& options = {});

/// Side of the cube that n spheres with mean r^3 fill to packing fraction phi.
double box_length_for_packing_fraction(std::size_t n, double mean_radius_cubed, double phi);

}  // namespace mesopart
