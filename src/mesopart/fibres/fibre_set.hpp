// FibreSet: fibres as the network analyses see them — spherocylinders, each an axis segment and
// a diameter D, in a Box. A rod of fused beads (bodies/shape.hpp rod_of_spheres) is the
// spherocylinder that wraps its beads; L is measured tip to tip, so L = D is a sphere and the
// axis segment has length L - D. The analyses (contacts, clusters, conductance, percolation)
// read only this, so they run the same on a live run, a saved trajectory and a generated start.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

struct FibreSet {
  Box box;
  std::vector<Vec3> centre;       ///< segment mid-point; anywhere (folded by the analyses)
  std::vector<Vec3> axis;         ///< unit direction (u and -u are the same fibre)
  std::vector<double> length;     ///< L, tip to tip (L >= D)
  std::vector<double> diameter;   ///< D > 0

  std::size_t size() const { return centre.size(); }
  bool empty() const { return centre.empty(); }
  /// Half the axis segment, (L - D) / 2: the segment runs centre -+ half_segment * axis.
  double half_segment(std::size_t i) const { return 0.5 * (length[i] - diameter[i]); }
  /// Appends one fibre (axis normalised here).
  void add(const Vec3& c, const Vec3& u, double l, double d);
  /// Volume of fibre i, pi D^2 (L - D) / 4 + pi D^3 / 6, and the sum over all fibres.
  double volume(std::size_t i) const;
  double total_volume() const;
  double longest() const;  ///< max L (0 when empty)
};

/// Checks the set before an analysis: sizes agree, D > 0 and finite, L >= D (L/D >= 1), axes
/// non-zero, and on every periodic axis the box longer than L_max + delta (a fibre must not meet
/// its own image). Throws Error naming `where` and the fix.
void check_fibres(const FibreSet& fibres, double delta, const std::string& where);

/// A connection between fibres i < j (or i == j never): the image of j displaced by
/// shift * box lengths is the one within reach of i, and `gap` is the surface-to-surface
/// distance (segment-segment distance minus (D_i + D_j) / 2; negative when they overlap).
/// Two fibres may be connected through more than one image in a small box: each is its own
/// contact, and such a pair closes a loop that wraps the box.
struct FibreContact {
  std::uint32_t i = 0, j = 0;
  Image shift{0, 0, 0};
  double gap = 0.0;
};

}  // namespace mesopart
