// The fibre count at which a random network first wraps the periodic box: fibres are added one
// at a time in their order in the set, each joined to those already there, and the count at
// which a cluster first wraps along each axis is recorded. Soft-core fibres are independent, so
// the first n of a set of N are a configuration of n; one pass of a realisation therefore gives
// its threshold n* exactly, and the wrapping probability R_L(eta) of the fixed-count ensemble is
// the fraction of realisations with n* <= n(eta) (Newman & Ziff, Phys. Rev. E 64, 016706
// (2001), carried over to the continuum). That makes the threshold sweep O(N) per realisation
// instead of a bisection over eta.
#pragma once
#include <array>
#include <cstddef>
#include <limits>

#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

struct FirstWrapping {
  static constexpr std::size_t never = std::numeric_limits<std::size_t>::max();
  /// Per axis x, y, z: the number of fibres (1-based count: fibres 0..n-1 present) at which a
  /// cluster first wraps along that axis; `never` if the whole set does not wrap that way or the
  /// axis is bounded.
  std::array<std::size_t, 3> axis{never, never, never};
  /// The first wrap along any axis: min of the three.
  std::size_t any = never;
  std::size_t contacts = 0;  ///< contacts (gap <= delta) found among all the fibres added
};

/// Adds the fibres of `fibres` in order; contacts are gap <= delta (FibreContact's gap), through
/// every periodic image in reach. Stops early once every periodic axis has wrapped when
/// `stop_when_all_wrap` (the sweep needs nothing after that). check_fibres is called first.
FirstWrapping first_wrapping(const FibreSet& fibres, double delta, bool stop_when_all_wrap = true);

}  // namespace mesopart
