// Coordination numbers of a granular packing: the contacts (pairs closer than r_i + r_j +
// tolerance under the minimum image) per particle, their mean and histogram, with optional
// iterative removal of rattlers (particles held by too few contacts to carry load).
// Walls are not seen here: pass wall contacts (or any others) in extra_contacts.
#pragma once
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

struct CoordinationOptions {
  /// Which species are measured (get a coordination number): empty measures all, else
  /// count_species[s] for species s. A measured particle's contacts with particles of any
  /// species not excluded below count, measured or not.
  std::vector<bool> count_species;
  /// Contacts with these species (e.g. a frozen substrate) are never counted, for anyone, and
  /// these particles are never measured. Empty: none excluded.
  std::vector<bool> exclude_partner_species;
  /// Only particles whose centre (folded into the box) lies in [lo, hi) are measured; their
  /// contacts with particles outside the region still count. Default: everywhere.
  std::optional<std::pair<Vec3, Vec3>> region;
  /// Removes rattlers iteratively: a particle with fewer than rattler_threshold contacts is
  /// dropped, its contacts no longer count for its partners, repeat until none is left. The
  /// test runs on every particle of a non-excluded species (measured or not), so the result is
  /// the unique "k-core" of the contact network, whatever the order of removal.
  bool remove_rattlers = false;
  /// Fewer contacts than this makes a rattler. Default 4 = d + 1, the fewest contacts that can
  /// hold a frictionless sphere in 3-D (O'Hern et al. 2003). Frictional packings are often
  /// analysed with 2 instead (friction lets two contacts hold a sphere); match the paper you
  /// compare with.
  int rattler_threshold = 4;
  /// Counts |r_ij| < r_i + r_j + contact_tolerance (a small positive value catches touching
  /// spheres whose distance is rounded up; a negative one counts only overlaps deeper than it).
  double contact_tolerance = 0.0;
  /// Species that are never rattlers (a frozen substrate: it holds grains up however few
  /// contacts its spheres have). Empty: none.
  std::vector<bool> never_rattler_species;
  /// Contacts this analysis cannot see (walls, bodies), one entry per local particle, added to
  /// its count before the rattler test and in the result. Empty: none.
  std::vector<int> extra_contacts;
};

struct CoordinationResult {
  /// contacts / counted (0 when nothing is counted).
  double mean = 0;
  /// histogram[z] = number of counted particles with z contacts (size: largest z + 1).
  std::vector<std::size_t> histogram;
  /// Particles measured (rattlers not included), rattlers removed among the particles that
  /// would have been measured, and the sum of z over the counted particles (a contact between
  /// two counted particles counts once at each end).
  std::size_t counted = 0, rattlers = 0, contacts = 0;
  /// Per local particle: its z, or -1 where it is not counted (excluded or filtered species,
  /// outside the region, or a rattler).
  std::vector<int> z;
};

/// Contacts among the local particles of p (ghosts ignored; the minimum image replaces them),
/// found with a cell grid in O(N). Throws Error if the largest contact distance
/// 2 r_max + tolerance exceeds half a periodic box length (a pair could touch twice).
/// Contacts are integers, so the result does not depend on the number of threads.
CoordinationResult coordination(const ParticleData& p, const Box& box,
                                const CoordinationOptions& opt = {});

}  // namespace mesopart
