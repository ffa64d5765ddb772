#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/random.hpp"

using namespace mesopart;

namespace {

Vec3 random_direction(CounterRng& rng) {
  const Vec3 v{rng.normal(), rng.normal(), rng.normal()};
  return v / norm(v);
}

/// Uniform on SO(3): a normalised 4-D Gaussian.
Quat random_orientation(CounterRng& rng) {
  return normalised(Quat{rng.normal(), rng.normal(), rng.normal(), rng.normal()});
}

std::vector<Quat> random_orientations(int count, std::uint64_t seed) {
  CounterRng rng(seed, StreamId::shape_sampling, 0);
  std::vector<Quat> out;
  for (int i = 0; i < count; ++i) out.push_back(random_orientation(rng));
  return out;
}

Vec3 body_axis(const Quat& q, int k) {
  Vec3 e{};
  e[k] = 1.0;
  return rotate(q, e);
}

/// The definition of P4 written out, at one direction n (the library uses a tensor form).
double cubatic_sum_at(const std::vector<Quat>& qs, const Vec3& n) {
  double sum = 0.0;
  for (const Quat& q : qs)
    for (int k = 0; k < 3; ++k) {
      const double c = dot(body_axis(q, k), n);
      sum += 35 * c * c * c * c - 30 * c * c + 3;
    }
  return sum / (14.0 * qs.size());
}

const Quat kArbitrary = from_axis_angle({0.3, -1.2, 0.7}, 1.234);

}  // namespace

TEST(NematicOrder, AlignedRodsGiveOneAndTheCommonAxis) {
  const Vec3 axis = Vec3{1.0, 2.0, -2.0} / 3.0;
  std::vector<Vec3> axes;
  for (int i = 0; i < 50; ++i) axes.push_back((i % 2 ? -1.0 : 1.0) * (0.5 + i) * axis);
  const NematicOrder order = nematic_order(axes);
  EXPECT_NEAR(order.s2, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(dot(order.director, axis)), 1.0, 1e-12);
  EXPECT_NEAR(order.q_tensor(0, 0), 1.5 * axis.x * axis.x - 0.5, 1e-12);
  EXPECT_NEAR(order.q_tensor(1, 2), 1.5 * axis.y * axis.z, 1e-12);
}

TEST(NematicOrder, QuaternionOverloadUsesTheNamedBodyAxis) {
  const std::vector<Quat> qs(30, kArbitrary);
  for (int k = 0; k < 3; ++k) {
    const NematicOrder order = nematic_order(qs, k);
    EXPECT_NEAR(order.s2, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(dot(order.director, body_axis(kArbitrary, k))), 1.0, 1e-12) << k;
  }
  EXPECT_THROW(nematic_order(qs, 3), Error);
  EXPECT_THROW(nematic_order(qs, -1), Error);
}

TEST(NematicOrder, IsotropicRodsAreNearZero) {
  CounterRng rng(11, StreamId::shape_sampling, 0);
  std::vector<Vec3> axes;
  for (int i = 0; i < 10000; ++i) axes.push_back(random_direction(rng));
  const NematicOrder order = nematic_order(axes);
  EXPECT_GT(order.s2, 0.0);  // the largest eigenvalue of a traceless tensor
  EXPECT_LT(order.s2, 0.05);
  EXPECT_NEAR(order.q_tensor.trace(), 0.0, 1e-12);
}

TEST(NematicOrder, RodsUniformInAPlaneGiveOneQuarter) {
  CounterRng rng(12, StreamId::shape_sampling, 0);
  std::vector<Vec3> axes;
  for (int i = 0; i < 10000; ++i) {
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    axes.push_back({std::cos(phi), std::sin(phi), 0.0});
  }
  const NematicOrder order = nematic_order(axes);
  // <u u^T> = diag(1/2, 1/2, 0), so Q = diag(1/4, 1/4, -1/2).
  EXPECT_NEAR(order.s2, 0.25, 0.02);
  EXPECT_NEAR(order.q_tensor(2, 2), -0.5, 1e-12);
  EXPECT_NEAR(order.director.z, 0.0, 1e-12);  // the director lies in the plane
}

TEST(NematicOrder, RejectsEmptyAndZeroAxes) {
  EXPECT_THROW(nematic_order(std::vector<Vec3>{}), Error);
  EXPECT_THROW(nematic_order(std::vector<Vec3>{{1, 0, 0}, {0, 0, 0}}), Error);
}

TEST(CubaticOrder, AlignedCubesGiveOneInAnyCommonFrame) {
  EXPECT_NEAR(cubatic_order(std::vector<Quat>(20, Quat::identity())), 1.0, 1e-12);
  const std::vector<Quat> qs(20, kArbitrary);
  const CubaticOrder order = cubatic_order_and_direction(qs);
  EXPECT_NEAR(order.p4, 1.0, 1e-10);
  double best_alignment = 0.0;
  for (int k = 0; k < 3; ++k)
    best_alignment =
        std::max(best_alignment, std::abs(dot(order.direction, body_axis(kArbitrary, k))));
  EXPECT_NEAR(best_alignment, 1.0, 1e-10);
}

TEST(CubaticOrder, QuarterTurnsAboutBodyAxesKeepPerfectOrder) {
  CounterRng rng(13, StreamId::shape_sampling, 0);
  std::vector<Quat> qs;
  for (int i = 0; i < 500; ++i) {
    Quat q = kArbitrary;
    for (int turn = 0; turn < 3; ++turn) {
      Vec3 e{};
      e[static_cast<int>(rng.next_u64() % 3)] = 1.0;
      const int quarters = static_cast<int>(rng.next_u64() % 4);
      q = q * from_axis_angle(e, quarters * 0.5 * std::numbers::pi);  // body-frame turn
    }
    qs.push_back(q);
  }
  EXPECT_NEAR(cubatic_order(qs), 1.0, 1e-10);
  // The rods' view of the same set is far from ordered: the turns really mixed the axes.
  EXPECT_LT(nematic_order(qs, 2).s2, 0.5);
}

TEST(CubaticOrder, RandomCubesAreNearZero) {
  const double p4 = cubatic_order(random_orientations(10000, 14));
  EXPECT_GT(p4, 0.0);  // a maximum over n of a zero-mean quantity
  EXPECT_LT(p4, 0.1);
}

TEST(CubaticOrder, MatchesTheDefinitionAndBeatsABruteForceSearch) {
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const std::vector<Quat> qs = random_orientations(12, seed);
    const CubaticOrder order = cubatic_order_and_direction(qs);
    EXPECT_NEAR(norm(order.direction), 1.0, 1e-12);
    EXPECT_NEAR(order.p4, cubatic_sum_at(qs, order.direction), 1e-12);
    // Dense Fibonacci grid on the sphere (spacing ~0.02 rad): no grid point may beat the result,
    // and the best one must come close to it (the maximiser found the global maximum).
    double grid_best = -1.0;
    const int points = 40000;
    const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int j = 0; j < points; ++j) {
      const double z = 1.0 - (j + 0.5) / points * 2.0;
      const double rho = std::sqrt(1.0 - z * z);
      grid_best = std::max(grid_best, cubatic_sum_at(qs, {rho * std::cos(golden_angle * j),
                                                          rho * std::sin(golden_angle * j), z}));
    }
    EXPECT_GE(order.p4, grid_best - 1e-12) << seed;
    EXPECT_NEAR(order.p4, grid_best, 5e-3) << seed;
  }
}

TEST(CubaticOrder, TwoDomainsFindTheBestMaximum) {
  // 7 cubes in one frame and 3 in another: g(n) has local maxima near both frames' axes, and
  // the result must not be stuck below the best of them, whatever the two frames are.
  CounterRng rng(24, StreamId::shape_sampling, 0);
  for (int trial = 0; trial < 10; ++trial) {
    const Quat majority = random_orientation(rng), minority = random_orientation(rng);
    std::vector<Quat> qs(7, majority);
    qs.insert(qs.end(), 3, minority);
    const CubaticOrder order = cubatic_order_and_direction(qs);
    // The maximum is at least the best of the two frames' axes: along a majority axis the
    // majority gives 0.7 and each minority cube at least -2/3 / 10, so that is >= 0.5.
    double expected = -1.0;
    for (int k = 0; k < 3; ++k)
      expected = std::max({expected, cubatic_sum_at(qs, body_axis(majority, k)),
                           cubatic_sum_at(qs, body_axis(minority, k))});
    EXPECT_GE(expected, 0.5 - 1e-12);
    EXPECT_GE(order.p4, expected - 1e-12) << trial;
    EXPECT_NEAR(order.p4, cubatic_sum_at(qs, order.direction), 1e-12);
  }
}

TEST(CubaticOrder, RejectsEmptyInput) {
  EXPECT_THROW(cubatic_order({}), Error);
}

TEST(OrientationAutocorrelation, IdenticalSetsGiveOne) {
  const std::vector<Quat> qs = random_orientations(1000, 31);
  for (int axis = 0; axis < 3; ++axis)
    for (int l = 1; l <= 2; ++l)
      EXPECT_NEAR(orientation_autocorrelation(qs, qs, axis, l), 1.0, 1e-12);
}

TEST(OrientationAutocorrelation, IndependentSetsGiveNearZero) {
  const std::vector<Quat> a = random_orientations(10000, 32), b = random_orientations(10000, 33);
  for (int l = 1; l <= 2; ++l) EXPECT_NEAR(orientation_autocorrelation(a, b, 2, l), 0.0, 0.03);
}

TEST(OrientationAutocorrelation, KnownTiltGivesLegendrePolynomials) {
  // Every body turned by theta about its own body x axis: the body z axis tilts by theta,
  // the body x axis stays put.
  const double theta = 0.7, c = std::cos(theta);
  const std::vector<Quat> q0 = random_orientations(100, 34);
  std::vector<Quat> qt;
  for (const Quat& q : q0) qt.push_back(q * from_axis_angle({1, 0, 0}, theta));
  EXPECT_NEAR(orientation_autocorrelation(q0, qt, 2, 1), c, 1e-12);
  EXPECT_NEAR(orientation_autocorrelation(q0, qt, 2, 2), 1.5 * c * c - 0.5, 1e-12);
  EXPECT_NEAR(orientation_autocorrelation(q0, qt, 0, 2), 1.0, 1e-12);
  EXPECT_THROW(orientation_autocorrelation(q0, qt, 2, 3), Error);
  EXPECT_THROW(orientation_autocorrelation(q0, {}, 2, 1), Error);
}
