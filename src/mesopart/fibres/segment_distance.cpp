#include "mesopart/fibres/segment_distance.hpp"

#include <algorithm>

namespace mesopart {

namespace {
double clamp(double v, double h) { return std::min(h, std::max(-h, v)); }
}  // namespace

// Minimises f(s, t) = |r + s u0 - t u1|^2, r = p0 - p1, a convex quadratic on the rectangle
// |s| <= h0, |t| <= h1. Clamping the free minimum's s, taking the best t for it and, if that t is
// clamped, the best s for the clamped t reaches the rectangle's minimum (Ericson, Real-Time
// Collision Detection, 5.1.9).
SegmentClosest closest_points(const Vec3& p0, const Vec3& u0, double h0, const Vec3& p1,
                              const Vec3& u1, double h1) {
  const Vec3 r = p0 - p1;
  const double b = dot(u0, u1), d = dot(u0, r), e = dot(u1, r);
  const double det = 1.0 - b * b;
  auto at = [&](double s, double t) { return SegmentClosest{s, t, norm2(r + s * u0 - t * u1)}; };
  // Below this the axes are parallel to round-off: the 2x2 solve would divide by noise, and the
  // minimum lies (to that round-off) on an edge of the rectangle, so the best of the four edge
  // minima is taken.
  constexpr double parallel = 1e-12;
  if (det <= parallel) {
    SegmentClosest best = at(-h0, clamp(e - b * h0, h1));
    for (const SegmentClosest& c : {at(h0, clamp(e + b * h0, h1)),
                                    at(clamp(-b * h1 - d, h0), -h1),
                                    at(clamp(b * h1 - d, h0), h1)})
      if (c.distance2 < best.distance2) best = c;
    return best;
  }
  double s = clamp((b * e - d) / det, h0);
  double t = b * s + e;
  if (t < -h1 || t > h1) {
    t = clamp(t, h1);
    s = clamp(b * t - d, h0);
  }
  return at(s, t);
}

}  // namespace mesopart
