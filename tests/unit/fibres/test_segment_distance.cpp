#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mesopart/fibres/fibre_set.hpp"
#include "mesopart/fibres/segment_distance.hpp"

namespace mesopart {
namespace {

Vec3 unit(Vec3 v) { return v / norm(v); }

// Oracle by another route: the minimum of the convex quadratic on the rectangle is either its
// free minimum (when inside) or the minimum on one of the four edges, each a 1-D clamp.
double oracle_distance2(const Vec3& p0, const Vec3& u0, double h0, const Vec3& p1, const Vec3& u1,
                        double h1) {
  auto f = [&](double s, double t) { return norm2(p0 + s * u0 - p1 - t * u1); };
  double best = HUGE_VAL;
  const Vec3 r = p0 - p1;
  const double b = dot(u0, u1), d = dot(u0, r), e = dot(u1, r);
  const double det = 1 - b * b;
  if (det > 1e-9) {
    const double s = (b * e - d) / det, t = (e - b * d) / det;
    if (std::abs(s) <= h0 && std::abs(t) <= h1) best = f(s, t);
  }
  for (double s : {-h0, h0}) best = std::min(best, f(s, std::clamp(b * s + e, -h1, h1)));
  for (double t : {-h1, h1}) best = std::min(best, f(std::clamp(b * t - d, -h0, h0), t));
  return best;
}

TEST(SegmentDistance, AgreesWithTheEdgeOracleOnRandomPairs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), h(0, 2);
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p0{u(rng), u(rng), u(rng)}, p1{u(rng), u(rng), u(rng)};
    const Vec3 a = unit({u(rng), u(rng), u(rng)});
    // One pair in four nearly parallel: the case a 2x2 solve gets wrong.
    const Vec3 b = n % 4 == 0 ? unit(a + 1e-9 * Vec3{u(rng), u(rng), u(rng)})
                              : unit({u(rng), u(rng), u(rng)});
    const double h0 = h(rng), h1 = n % 7 == 0 ? 0.0 : h(rng);
    const SegmentClosest c = closest_points(p0, a, h0, p1, b, h1);
    ASSERT_LE(std::abs(c.s), h0);
    ASSERT_LE(std::abs(c.t), h1);
    EXPECT_NEAR(c.distance2, norm2(p0 + c.s * a - p1 - c.t * b), 1e-12);
    EXPECT_NEAR(c.distance2, oracle_distance2(p0, a, h0, p1, b, h1), 1e-12) << "pair " << n;
  }
}

TEST(SegmentDistance, KnownGeometries) {
  const Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  // Crossing at right angles, 0.5 apart along z.
  EXPECT_NEAR(closest_points({0, 0, 0}, x, 1, {0, 0, 0.5}, y, 1).distance2, 0.25, 1e-15);
  // Collinear, tips 1 apart: segments [-1, 1] and [2, 4] on x.
  EXPECT_NEAR(closest_points({0, 0, 0}, x, 1, {3, 0, 0}, -1.0 * x, 1).distance2, 1.0, 1e-15);
  // Parallel side by side, overlapping in extent: the perpendicular distance.
  EXPECT_NEAR(closest_points({0, 0, 0}, z, 2, {0.3, 0, 1}, z, 2).distance2, 0.09, 1e-15);
  // Parallel, offset past the ends: from tip to tip.
  EXPECT_NEAR(closest_points({0, 0, 0}, z, 1, {0.3, 0, 2.4}, z, 1).distance2, 0.09 + 0.16,
              1e-15);
  // T: the end of one meets the middle of the other.
  EXPECT_NEAR(closest_points({0, 0, 0}, x, 1, {0, 1.5, 0}, y, 1).distance2, 0.25, 1e-15);
  // Points (h = 0): the plain distance, whatever the axes.
  EXPECT_NEAR(closest_points({0, 0, 0}, x, 0, {1, 2, 2}, y, 0).distance2, 9.0, 1e-15);
}

TEST(FibreSet, VolumeAndChecks) {
  FibreSet f;
  f.box = Box::cube(10.0);
  f.add({1, 1, 1}, {0, 0, 2}, 4.0, 1.0);
  f.add({5, 5, 5}, {1, 0, 0}, 1.0, 1.0);  // a sphere
  EXPECT_NEAR(f.axis[0].z, 1.0, 0.0);
  EXPECT_NEAR(f.volume(0), M_PI * 3.0 / 4.0 + M_PI / 6.0, 1e-14);
  EXPECT_NEAR(f.volume(1), M_PI / 6.0, 1e-15);
  EXPECT_NO_THROW(check_fibres(f, 0.5, "test"));
  EXPECT_THROW(check_fibres(f, -0.1, "test"), std::runtime_error);
  EXPECT_THROW(check_fibres(f, 6.0, "test"), std::runtime_error);  // 4 + 6 >= 10
  f.length[1] = 0.5;
  EXPECT_THROW(check_fibres(f, 0.0, "test"), std::runtime_error);  // L/D < 1
}

}  // namespace
}  // namespace mesopart
