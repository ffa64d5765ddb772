#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/events/convex_polyhedron.hpp"
#include "mesopart/events/polyhedron_contact.hpp"

using namespace mesopart;

namespace {

constexpr double kTolerance = 1e-10;  // contact tolerance, absolute (edge 1)

Quat random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  return normalised(Quat{gauss(rng), gauss(rng), gauss(rng), gauss(rng)});
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  const Vec3 g{gauss(rng), gauss(rng), gauss(rng)};
  return g / norm(g);
}

/// The rotation taking unit `from` onto unit `to`.
Quat rotation_between(const Vec3& from, const Vec3& to) {
  return from_axis_angle(cross(from, to), std::acos(std::clamp(dot(from, to), -1.0, 1.0)));
}

/// Points on the surface of a placed body: vertices, points along every edge and random points
/// on every face (fan triangles, uniform barycentric weights).
std::vector<Vec3> surface_samples(const ConvexPolyhedron& p, const BodyPose& pose, int per_face,
                                  std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto place = [&](const Vec3& v) { return pose.position + rotate(pose.orientation, v); };
  std::vector<Vec3> samples;
  for (const Vec3& v : p.vertices()) samples.push_back(place(v));
  for (const auto& [i, j] : p.edges())
    for (int k = 1; k < 20; ++k)
      samples.push_back(place(p.vertices()[i] + (p.vertices()[j] - p.vertices()[i]) * (k / 20.0)));
  for (const PolyhedronFace& f : p.faces())
    for (int s = 0; s < per_face; ++s) {
      const std::size_t t = 1 + static_cast<std::size_t>(u01(rng) * (f.vertex_loop.size() - 2));
      double x = u01(rng), y = u01(rng);
      if (x + y > 1.0) {
        x = 1.0 - x;
        y = 1.0 - y;
      }
      const Vec3& a = p.vertices()[f.vertex_loop[0]];
      const Vec3& b = p.vertices()[f.vertex_loop[t]];
      const Vec3& c = p.vertices()[f.vertex_loop[t + 1]];
      samples.push_back(place(a + (b - a) * x + (c - a) * y));
    }
  return samples;
}

/// Signed distance of a space point to a placed body's surface, outside positive (exact for
/// points inside or near a face, a lower bound elsewhere: enough to test "on the surface").
double signed_face_distance(const ConvexPolyhedron& p, const BodyPose& pose, const Vec3& x) {
  const Vec3 body = rotate_inverse(pose.orientation, x - pose.position);
  double worst = -std::numeric_limits<double>::infinity();
  for (const PolyhedronFace& f : p.faces()) worst = std::max(worst, dot(f.normal, body) - f.offset);
  return worst;
}

/// The slow reference contact time: step both exact flights by dt, then bisect on the
/// separating-axis overlap to round-off. -1 when they do not overlap in [0, t_max].
double stepped_contact_time(const ConvexPolyhedron& a, const FreeFlight& fa,
                            const ConvexPolyhedron& b, const FreeFlight& fb, double t_max,
                            double dt) {
  auto overlapping = [&](double t) {
    return overlap(a, pose_at(fa, t), b, pose_at(fb, t)).overlapping;
  };
  for (double t = dt; t <= t_max + dt; t += dt) {
    if (!overlapping(t)) continue;
    double lo = t - dt, hi = t;
    for (int k = 0; k < 100 && hi - lo > 1e-15; ++k) {
      const double mid = 0.5 * (lo + hi);
      (overlapping(mid) ? hi : lo) = mid;
    }
    return lo;
  }
  return -1.0;
}

struct Pair {
  FreeFlight a, b;
};

/// B starts 2-3 edges from A and heads for it (with scatter); spin up to max_spin rad/time.
Pair random_pair(std::mt19937_64& rng, double max_spin) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Pair pair;
  pair.a.orientation = random_orientation(rng);
  pair.b.orientation = random_orientation(rng);
  const Vec3 direction = random_unit(rng);
  pair.b.position = direction * (2.0 + u01(rng));
  pair.a.velocity = random_unit(rng) * (0.3 * u01(rng));
  pair.b.velocity = (-direction + 0.35 * random_unit(rng)) * (0.5 + u01(rng));
  pair.a.angular_velocity = random_unit(rng) * (max_spin * u01(rng));
  pair.b.angular_velocity = random_unit(rng) * (max_spin * u01(rng));
  return pair;
}

// --- separating axes and distances on configurations with known answers ----------------------

TEST(SeparatingAxisTest, FaceFaceGapAndPenetration) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const BodyPose a{{0, 0, 0}, Quat::identity()};
  const AxisSeparation apart = overlap(cube, a, cube, {{1.3, 0.2, -0.1}, Quat::identity()});
  EXPECT_FALSE(apart.overlapping);
  EXPECT_NEAR(apart.separation, 0.3, 1e-15);
  EXPECT_NEAR(apart.axis.x, 1.0, 1e-15);
  const AxisSeparation behind = overlap(cube, a, cube, {{0.1, -1.25, 0.3}, Quat::identity()});
  EXPECT_NEAR(behind.separation, 0.25, 1e-15);
  EXPECT_NEAR(behind.axis.y, -1.0, 1e-15);  // from a towards b
  const AxisSeparation into = overlap(cube, a, cube, {{0.9, 0.0, 0.05}, Quat::identity()});
  EXPECT_TRUE(into.overlapping);
  EXPECT_NEAR(into.separation, -0.1, 1e-15);  // the penetration depth
  EXPECT_NEAR(feature_distance(cube, a, cube, {{1.3, 0.2, -0.1}, Quat::identity()}), 0.3, 1e-15);
}

TEST(SeparatingAxisTest, EdgeEdgeAt45DegreesIsExactAndGjkAgrees) {
  // A turned 45 degrees about z has an edge along z at x = sqrt(2)/2; B turned 45 degrees about
  // y has an edge along y at x = D - sqrt(2)/2: they are D - sqrt(2) apart along x.
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const double d_centres = 2.0, expected = d_centres - std::numbers::sqrt2;
  const BodyPose a{{0, 0, 0}, from_axis_angle({0, 0, 1}, std::numbers::pi / 4)};
  const BodyPose b{{d_centres, 0, 0}, from_axis_angle({0, 1, 0}, std::numbers::pi / 4)};
  const AxisSeparation sat = overlap(cube, a, cube, b);
  EXPECT_NEAR(sat.separation, expected, 1e-15);
  EXPECT_NEAR(std::abs(sat.axis.x), 1.0, 1e-15);
  EXPECT_GT(sat.axis.x, 0.0);
  const SeparationDistance d = distance(cube, a, cube, b);
  EXPECT_FALSE(d.overlapping);
  EXPECT_NEAR(d.lower, expected, 1e-14);
  EXPECT_NEAR(d.upper, expected, 1e-12);
  EXPECT_NEAR(norm(d.point_a - Vec3{std::numbers::sqrt2 / 2, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(norm(d.point_b - Vec3{d_centres - std::numbers::sqrt2 / 2, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(feature_distance(cube, a, cube, b), expected, 1e-14);
}

TEST(SeparatingAxisTest, VertexFaceDistanceAndClosestPoints) {
  // A's body diagonal turned onto x: its vertex (a/2)(1,1,1) sits at x = sqrt(3)/2 and faces
  // B's face x = D - 1/2.
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const Vec3 diagonal = Vec3{1, 1, 1} / std::sqrt(3.0);
  const BodyPose a{{0, 0, 0}, rotation_between(diagonal, {1, 0, 0})};
  const BodyPose b{{2.0, 0.1, -0.05}, Quat::identity()};
  const double expected = 2.0 - 0.5 - std::sqrt(3.0) / 2;
  EXPECT_NEAR(overlap(cube, a, cube, b).separation, expected, 1e-15);
  const SeparationDistance d = distance(cube, a, cube, b);
  EXPECT_NEAR(d.lower, expected, 1e-14);
  EXPECT_NEAR(d.upper, expected, 1e-12);
  EXPECT_NEAR(norm(d.point_a - Vec3{std::sqrt(3.0) / 2, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(feature_distance(cube, a, cube, b), expected, 1e-14);
  // Moved in by more than the gap, the pair overlaps and the distance is zero.
  const BodyPose b_in{{2.0 - expected - 0.01, 0.1, -0.05}, Quat::identity()};
  EXPECT_TRUE(distance(cube, a, cube, b_in).overlapping);
  EXPECT_NEAR(overlap(cube, a, cube, b_in).separation, -0.01, 1e-15);
  EXPECT_EQ(feature_distance(cube, a, cube, b_in), 0.0);
}

TEST(Distance, IsALowerBoundOfSampledSurfaceDistancesForRandomPoses) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const std::vector<Vec3> tetra_points{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const ConvexPolyhedron tetra = ConvexPolyhedron::from_vertices(tetra_points);
  int separated = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const ConvexPolyhedron& other = trial % 2 == 0 ? cube : tetra;
    const BodyPose a{{0, 0, 0}, random_orientation(rng)};
    const BodyPose b{random_unit(rng) * (1.0 + 1.2 * u01(rng)), random_orientation(rng)};
    const SeparationDistance d = distance(cube, a, other, b);
    const double exact = feature_distance(cube, a, other, b);
    const AxisSeparation sat = overlap(cube, a, other, b);
    EXPECT_EQ(d.overlapping, exact == 0.0) << trial;
    if (d.overlapping) continue;
    ++separated;
    EXPECT_LE(d.lower, exact + 1e-14) << trial;
    EXPECT_GE(d.upper, exact - 1e-14) << trial;
    EXPECT_NEAR(d.upper, exact, 1e-11) << trial;
    // Far from contact the lower bound is GJK's alone (no axis test): it has converged too.
    EXPECT_NEAR(d.lower, exact, 1e-11) << trial;
    EXPECT_LE(sat.separation, exact + 1e-14) << trial;
    EXPECT_NEAR(norm(d.point_b - d.point_a), d.upper, 1e-14);
    const std::vector<Vec3> on_a = surface_samples(cube, a, 120, rng);
    const std::vector<Vec3> on_b = surface_samples(other, b, 120, rng);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vec3& p : on_a)
      for (const Vec3& q : on_b) sampled = std::min(sampled, norm(q - p));
    EXPECT_LE(d.lower, sampled + 1e-14) << trial;
    EXPECT_LE(exact, sampled + 1e-14) << trial;
    EXPECT_LT(sampled - exact, 0.1) << trial;  // the sampling is dense enough to mean something
  }
  EXPECT_GT(separated, 15);
}

TEST(ContactGeometry, FaceFacePatchCentroidAndEdgeEdgeCrossing) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  // Face on face, B shifted sideways: the common square's centre.
  const ContactGeometry faces =
      contact_geometry(cube, {{0, 0, 0}, Quat::identity()}, cube,
                       {{1.0 + 1e-11, 0.3, -0.2}, Quat::identity()}, 1e-9);
  EXPECT_NEAR(norm(faces.normal - Vec3{1, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(norm(faces.point - Vec3{0.5, 0.15, -0.1}), 0.0, 1e-10);
  // Edge on edge at 45 degrees, touching: the crossing of the two edges.
  const BodyPose a{{0, 0, 0}, from_axis_angle({0, 0, 1}, std::numbers::pi / 4)};
  const BodyPose b{{std::numbers::sqrt2 + 1e-11, 0.1, 0.2},
                   from_axis_angle({0, 1, 0}, std::numbers::pi / 4)};
  const ContactGeometry edges = contact_geometry(cube, a, cube, b, 1e-9);
  EXPECT_NEAR(norm(edges.normal - Vec3{1, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(norm(edges.point - Vec3{std::numbers::sqrt2 / 2, 0, 0.2}), 0.0, 1e-10);
  // A small cube (edge 0.6) on the big one's +x face, overhanging in y: the common rectangle
  // spans y in [0.1, 0.5], z in [-0.3, 0.3] (not the mean of the two face centres, y = 0.2).
  const ConvexPolyhedron small = ConvexPolyhedron::cube(0.6);
  const ContactGeometry overhang =
      contact_geometry(cube, {{0, 0, 0}, Quat::identity()}, small,
                       {{0.8 + 1e-11, 0.4, 0.0}, Quat::identity()}, 1e-9);
  EXPECT_NEAR(norm(overhang.point - Vec3{0.5, 0.3, 0.0}), 0.0, 1e-10);
  // A cube turned 45 degrees about y resting edge-down on the +z face, its edge (along y,
  // y in [0.3, 1.3]) half off the face (y <= 0.5): the middle of the part on the face.
  const BodyPose tilted{{0.1, 0.8, 0.5 + std::numbers::sqrt2 / 2 + 1e-11},
                        from_axis_angle({0, 1, 0}, std::numbers::pi / 4)};
  const ContactGeometry edge_on_face =
      contact_geometry(cube, {{0, 0, 0}, Quat::identity()}, cube, tilted, 1e-9);
  EXPECT_NEAR(norm(edge_on_face.normal - Vec3{0, 0, 1}), 0.0, 1e-15);
  EXPECT_NEAR(norm(edge_on_face.point - Vec3{0.1, 0.4, 0.5}), 0.0, 1e-10);
}

// --- contact prediction -----------------------------------------------------------------------

TEST(PredictCollision, VertexOnFaceInTranslationAtTheAnalyticTime) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  FreeFlight a, b;
  a.orientation = rotation_between(Vec3{1, 1, 1} / std::sqrt(3.0), {1, 0, 0});
  b.position = {3.0, 0.1, 0.0};
  b.velocity = {-1.0, 0.02, 0.0};
  const double exact = 3.0 - 0.5 - std::sqrt(3.0) / 2;  // gap / closing speed 1
  const PredictedContact c = predict_collision(cube, a, cube, b, 5.0, kTolerance);
  ASSERT_TRUE(c.found);
  EXPECT_LE(c.time, exact);
  EXPECT_NEAR(c.time, exact, kTolerance);
  EXPECT_LE(c.gap, kTolerance);
  EXPECT_LE(c.iterations, 3);  // the gap along the face normal closes linearly: one step
  EXPECT_NEAR(norm(c.contact.normal - Vec3{1, 0, 0}), 0.0, 1e-14);
  EXPECT_NEAR(norm(c.contact.point - Vec3{std::sqrt(3.0) / 2, 0, 0}), 0.0, 1e-9);
}

TEST(PredictCollision, BoundingSpheresRejectPairsThatCannotMeet) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  FreeFlight a, b;
  b.position = {3.0, 0.0, 0.0};
  b.velocity = {1.0, 0.0, 0.0};  // receding
  b.angular_velocity = {0.0, 5.0, 0.0};
  PredictedContact c = predict_collision(cube, a, cube, b, 100.0, kTolerance);
  EXPECT_FALSE(c.found);
  EXPECT_EQ(c.iterations, 0);
  EXPECT_EQ(c.checked_until, 100.0);
  b.position = {3.0, 1.8, 0.0};  // passing by with impact parameter 1.8 > sqrt(3)
  b.velocity = {-1.0, 0.0, 0.0};
  c = predict_collision(cube, a, cube, b, 100.0, kTolerance);
  EXPECT_FALSE(c.found);
  EXPECT_EQ(c.iterations, 0);
  b.position = {3.0, 0.0, 0.0};  // heading in, but t_max is before the spheres touch
  b.angular_velocity = {};
  c = predict_collision(cube, a, cube, b, 1.0, kTolerance);
  EXPECT_FALSE(c.found);
  EXPECT_EQ(c.iterations, 0);
  c = predict_collision(cube, a, cube, b, 3.0, kTolerance);
  EXPECT_TRUE(c.found);
  EXPECT_NEAR(c.time, 2.0, kTolerance);
}

TEST(PredictCollision, RefusesBodiesThatOverlapAtTheStart) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  FreeFlight a, b;
  b.position = {0.9, 0.0, 0.0};
  EXPECT_THROW(predict_collision(cube, a, cube, b, 1.0, kTolerance), Error);
  b.position = {2.0, 0.0, 0.0};
  EXPECT_THROW(predict_collision(cube, a, cube, b, 1.0, 0.0), Error);
}

/// Random pairs against the stepped reference (reference_dt small enough that the corners of
/// the spinning cubes move much less than a grazing overlap is deep).
void check_against_stepping(double max_spin, std::uint64_t seed, int pairs, double reference_dt,
                            const ConvexPolyhedron& other = ConvexPolyhedron::cube(1.0)) {
  std::mt19937_64 rng(seed);
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const double t_max = 4.0;
  int hits = 0;
  for (int trial = 0; trial < pairs; ++trial) {
    const Pair pair = random_pair(rng, max_spin);
    const PredictedContact c = predict_collision(cube, pair.a, other, pair.b, t_max, kTolerance);
    const double reference = stepped_contact_time(cube, pair.a, other, pair.b, t_max, reference_dt);
    ASSERT_EQ(c.found, reference >= 0.0)
        << "trial " << trial << " reference " << reference << " predicted " << c.time;
    EXPECT_EQ(c.checked_until, c.found ? c.time : t_max);
    if (!c.found) continue;
    ++hits;
    const BodyPose pa = pose_at(pair.a, c.time), pb = pose_at(pair.b, c.time);
    EXPECT_FALSE(overlap(cube, pa, other, pb).overlapping) << trial;
    const double gap = feature_distance(cube, pa, other, pb);
    EXPECT_GT(gap, 0.0) << trial;
    EXPECT_LE(gap, kTolerance) << trial;
    EXPECT_NEAR(norm(c.contact.normal), 1.0, 1e-14);
    EXPECT_NEAR(signed_face_distance(cube, pa, c.contact.point), 0.0, 1e-9) << trial;
    EXPECT_NEAR(signed_face_distance(other, pb, c.contact.point), 0.0, 1e-9) << trial;
    const Vec3 u_a =
        pair.a.velocity + cross(pair.a.angular_velocity, c.contact.point - pa.position);
    const Vec3 u_b =
        pair.b.velocity + cross(pair.b.angular_velocity, c.contact.point - pb.position);
    const double approach = -dot(u_b - u_a, c.contact.normal);
    EXPECT_GT(approach, 0.0) << trial;
    // The prediction stops short of contact by the gap (<= tolerance), i.e. by about
    // gap / approach in time (1e-9 for a grazing approach at 0.1): never after the contact,
    // and equal to it once that is added.
    EXPECT_LE(c.time, reference + 1e-13) << trial;
    EXPECT_NEAR(c.time + gap / approach, reference, 1e-9 * reference) << trial;
  }
  EXPECT_GT(hits, pairs / 3);
}

TEST(PredictCollision, MatchesFineSteppingForTranslatingCubes) {
  check_against_stepping(0.0, 11, 100, 2e-3);
}

TEST(PredictCollision, MatchesFineSteppingForSpinningCubes) {
  check_against_stepping(4.0, 12, 100, 2e-3);
}

TEST(PredictCollision, MatchesFineSteppingForCubesMeetingOctahedra) {
  // Any convex polyhedron in translation (its exact flight); the octahedron's inertia is
  // isotropic too, so spinning flights are exact for it as well.
  const std::vector<Vec3> octa_points{{0.8, 0, 0},  {-0.8, 0, 0}, {0, 0.8, 0},
                                      {0, -0.8, 0}, {0, 0, 0.8},  {0, 0, -0.8}};
  const ConvexPolyhedron octahedron = ConvexPolyhedron::from_vertices(octa_points);
  check_against_stepping(0.0, 21, 40, 2e-3, octahedron);
  check_against_stepping(4.0, 22, 40, 2e-3, octahedron);
}

TEST(PredictCollision, MatchesFineSteppingForAShapeWithMoreVerticesThanTheInPlaceScratch) {
  // A truncated octahedron: the 24 permutations of (0, +-1, +-2), isotropic inertia. Its
  // vertices overflow the 16 a prediction keeps in place, so the heap path is the one used.
  std::vector<Vec3> points;
  const double s = 0.35;
  for (const double a : {-1.0, 1.0})
    for (const double b : {-2.0, 2.0}) {
      points.push_back(Vec3{0, a, b} * s), points.push_back(Vec3{0, b, a} * s);
      points.push_back(Vec3{a, 0, b} * s), points.push_back(Vec3{b, 0, a} * s);
      points.push_back(Vec3{a, b, 0} * s), points.push_back(Vec3{b, a, 0} * s);
    }
  const ConvexPolyhedron truncated = ConvexPolyhedron::from_vertices(points);
  ASSERT_EQ(truncated.vertices().size(), 24u);
  check_against_stepping(0.0, 31, 30, 2e-3, truncated);
  check_against_stepping(4.0, 32, 30, 2e-3, truncated);
}

TEST(PredictCollision, IterationCapReportsHowFarTheSearchGot) {
  std::mt19937_64 rng(31);
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  const Pair pair = random_pair(rng, 4.0);
  const PredictedContact full = predict_collision(cube, pair.a, cube, pair.b, 4.0, kTolerance);
  ASSERT_TRUE(full.found);
  ASSERT_GT(full.iterations, 3);
  const PredictedContact capped = predict_collision(cube, pair.a, cube, pair.b, 4.0, kTolerance, 3);
  EXPECT_FALSE(capped.found);
  EXPECT_EQ(capped.iterations, 3);
  EXPECT_GT(capped.checked_until, 0.0);
  EXPECT_LT(capped.checked_until, full.time);
  // Re-predicting from there finds the same contact.
  FreeFlight a = pair.a, b = pair.b;
  const BodyPose pa = pose_at(a, capped.checked_until), pb = pose_at(b, capped.checked_until);
  a.position = pa.position;
  a.orientation = pa.orientation;
  b.position = pb.position;
  b.orientation = pb.orientation;
  const PredictedContact resumed = predict_collision(cube, a, cube, b, 4.0, kTolerance);
  ASSERT_TRUE(resumed.found);
  EXPECT_NEAR(capped.checked_until + resumed.time, full.time, 1e-9);
}

TEST(PredictCollision, MatchesFineSteppingForFastSpinningCubes) {
  // 20 rad per unit time: with a 2e-3 reference step a few grazing corner hits are missed by
  // the reference (not by the prediction), so the reference steps 10 times finer.
  check_against_stepping(20.0, 14, 30, 2e-4);
}

// --- impulses -----------------------------------------------------------------------------

struct Totals {
  Vec3 momentum, angular_momentum;  // angular about the origin
  double energy = 0.0;
};

Mat3 space_inertia(const Mat3& body, const Quat& q) {
  const Mat3 r = to_rotation_matrix(q);
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) out(i, j) += r(i, k) * body(k, l) * r(j, l);
  return out;
}

Totals totals(const std::vector<CollidingBody>& bodies, const std::vector<Mat3>& inertia) {
  Totals t;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const CollidingBody& b = bodies[k];
    const Vec3 spin = mat_vec(inertia[k], b.angular_velocity);
    t.momentum += b.mass * b.velocity;
    t.angular_momentum += b.mass * cross(b.position, b.velocity) + spin;
    t.energy += 0.5 * b.mass * norm2(b.velocity) + 0.5 * dot(b.angular_velocity, spin);
  }
  return t;
}

double normal_velocity(const CollidingBody& a, const CollidingBody& b, const ContactGeometry& c) {
  const Vec3 u_a = a.velocity + cross(a.angular_velocity, c.point - a.position);
  const Vec3 u_b = b.velocity + cross(b.angular_velocity, c.point - b.position);
  return dot(u_b - u_a, c.normal);
}

TEST(ResolveCollision, ConservesMomentaAndEnergyAndReversesTheNormalVelocity) {
  // Boxes 1 x 2 x 3 (anisotropic inertia) and cubes, of different masses, brought into contact
  // by translation (exact for any shape), then given random spins before the impulse.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Vec3> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back({(k & 1) ? 0.5 : -0.5, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.5 : -1.5});
  const ConvexPolyhedron box = ConvexPolyhedron::from_vertices(corners);
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  int resolved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const ConvexPolyhedron& shape_a = box;
    const ConvexPolyhedron& shape_b = trial % 2 ? box : cube;
    FreeFlight fa, fb;
    fa.orientation = random_orientation(rng);
    fb.orientation = random_orientation(rng);
    const Vec3 direction = random_unit(rng);
    fb.position = direction * 4.0;
    fb.velocity = (-direction + 0.2 * random_unit(rng)) * (0.5 + u01(rng));
    const PredictedContact c = predict_collision(shape_a, fa, shape_b, fb, 20.0, kTolerance);
    if (!c.found) continue;
    const double mass_a = 1.0 + u01(rng), mass_b = 0.5 + 2.0 * u01(rng);
    const BodyPose pa = pose_at(fa, c.time), pb = pose_at(fb, c.time);
    std::vector<Mat3> inertia{space_inertia(shape_a.inertia_tensor(mass_a), pa.orientation),
                              space_inertia(shape_b.inertia_tensor(mass_b), pb.orientation)};
    std::vector<CollidingBody> bodies{
        {mass_a, space_inverse_inertia(shape_a.inertia_tensor(mass_a), pa.orientation), pa.position,
         fa.velocity, random_unit(rng) * u01(rng)},
        {mass_b, space_inverse_inertia(shape_b.inertia_tensor(mass_b), pb.orientation), pb.position,
         fb.velocity, random_unit(rng) * u01(rng)}};
    if (normal_velocity(bodies[0], bodies[1], c.contact) > 0.0)
      for (CollidingBody& body : bodies) {  // time-reverse: approaching instead
        body.velocity = -body.velocity;
        body.angular_velocity = -body.angular_velocity;
      }
    const double before_normal = normal_velocity(bodies[0], bodies[1], c.contact);
    const Totals before = totals(bodies, inertia);
    const double j = resolve_collision(bodies[0], bodies[1], c.contact);
    const Totals after = totals(bodies, inertia);
    ++resolved;
    EXPECT_GT(j, 0.0);
    const double p_scale = norm(before.momentum) + mass_a + mass_b;
    EXPECT_NEAR(norm(after.momentum - before.momentum), 0.0, 1e-14 * p_scale) << trial;
    EXPECT_NEAR(norm(after.angular_momentum - before.angular_momentum), 0.0, 1e-13 * p_scale * 4)
        << trial;
    const Vec3 elsewhere{-3.0, 2.0, 7.0};  // angular momentum about another point
    EXPECT_NEAR(norm((after.angular_momentum - cross(elsewhere, after.momentum)) -
                     (before.angular_momentum - cross(elsewhere, before.momentum))),
                0.0, 1e-12 * p_scale);
    EXPECT_NEAR(after.energy, before.energy, 1e-14 * before.energy) << trial;
    EXPECT_NEAR(normal_velocity(bodies[0], bodies[1], c.contact), -before_normal,
                1e-13 * std::abs(before_normal))
        << trial;
    // A second call sees a separating pair and does nothing.
    EXPECT_EQ(resolve_collision(bodies[0], bodies[1], c.contact), 0.0);
  }
  EXPECT_GT(resolved, 20);
}

TEST(ResolveCollision, HeadOnFaceCollisionOfEqualCubesSwapsVelocitiesWithoutSpin) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  FreeFlight fa, fb;
  fa.position = {-1.0, 0.0, 0.0};
  fa.velocity = {1.0, 0.0, 0.0};
  fb.position = {1.0, 0.0, 0.0};
  fb.velocity = {-0.5, 0.0, 0.0};
  const PredictedContact c = predict_collision(cube, fa, cube, fb, 10.0, kTolerance);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.time, 1.0 / 1.5, kTolerance);
  EXPECT_NEAR(norm(c.contact.normal - Vec3{1, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(std::hypot(c.contact.point.y, c.contact.point.z), 0.0, 1e-14);  // patch centre
  const double mass = 2.0;
  const Mat3 inverse_inertia = space_inverse_inertia(cube.inertia_tensor(mass), Quat::identity());
  CollidingBody a{mass, inverse_inertia, pose_at(fa, c.time).position, fa.velocity, {}};
  CollidingBody b{mass, inverse_inertia, pose_at(fb, c.time).position, fb.velocity, {}};
  resolve_collision(a, b, c.contact);
  EXPECT_NEAR(norm(a.velocity - fb.velocity), 0.0, 1e-15);
  EXPECT_NEAR(norm(b.velocity - fa.velocity), 0.0, 1e-15);
  EXPECT_LT(norm(a.angular_velocity) + norm(b.angular_velocity), 1e-14);
  // Predicting again from the contact with the new velocities finds nothing: the touching,
  // separating pair is stepped over, not collided again.
  fa.position = a.position;
  fa.velocity = a.velocity;
  fb.position = b.position;
  fb.velocity = b.velocity;
  EXPECT_FALSE(predict_collision(cube, fa, cube, fb, 10.0, kTolerance).found);
}

TEST(PeriodicBox, NearestImageMovesTheSecondBodyNextToTheFirst) {
  const Box box = Box::cube(10.0);
  FreeFlight a, b;
  a.position = {0.5, 5.0, 5.0};
  b.position = {9.8, 5.0, 5.0};
  const FreeFlight image = nearest_image(box, a, b);
  EXPECT_NEAR(image.position.x, -0.2, 1e-14);
  EXPECT_EQ(image.position.y, 5.0);
}

}  // namespace
