// Closest points of two line segments, each given as a centre, a unit direction and a half
// length (a spherocylinder's axis): the geometry of fibre contacts and overlap tests.
#pragma once
#include "mesopart/core/vec3.hpp"

namespace mesopart {

struct SegmentClosest {
  double s = 0.0;         ///< parameter on the first segment, in [-h0, h0]
  double t = 0.0;         ///< parameter on the second, in [-h1, h1]
  double distance2 = 0.0; ///< |p0 + s u0 - (p1 + t u1)|^2
};

/// Segments p0 + s u0 (|s| <= h0) and p1 + t u1 (|t| <= h1), u0 and u1 unit vectors, h >= 0
/// (h = 0 is a point). Exact for parallel segments too (then one of the closest pairs).
SegmentClosest closest_points(const Vec3& p0, const Vec3& u0, double h0, const Vec3& p1,
                              const Vec3& u1, double h1);

}  // namespace mesopart
