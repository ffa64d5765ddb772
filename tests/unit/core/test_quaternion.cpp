#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/random.hpp"

using namespace mesopart;

namespace {

Quat random_quat(CounterRng& rng, double scale = 1.0) {
  return Quat{scale * (2 * rng.uniform() - 1), scale * (2 * rng.uniform() - 1),
              scale * (2 * rng.uniform() - 1), scale * (2 * rng.uniform() - 1)};
}

Vec3 random_vec(CounterRng& rng) {
  return {4 * rng.uniform() - 2, 4 * rng.uniform() - 2, 4 * rng.uniform() - 2};
}

void expect_quat_near(const Quat& a, const Quat& b, double tol) {
  EXPECT_NEAR(a.w, b.w, tol);
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(Quaternion, HamiltonProductOfUnits) {
  const Quat i{0, 1, 0, 0}, j{0, 0, 1, 0}, k{0, 0, 0, 1};
  EXPECT_EQ(i * j, k);
  EXPECT_EQ(j * k, i);
  EXPECT_EQ(k * i, j);
  EXPECT_EQ(j * i, -k);
  EXPECT_EQ(i * i, (Quat{-1, 0, 0, 0}));
  EXPECT_EQ(i * j * k, (Quat{-1, 0, 0, 0}));  // i j k = -1
}

TEST(Quaternion, ProductIsAssociativeAndNormIsMultiplicative) {
  CounterRng rng(11, StreamId::lattice_jitter, 0);
  for (int t = 0; t < 200; ++t) {
    const Quat a = random_quat(rng, 2.0), b = random_quat(rng), c = random_quat(rng, 3.0);
    expect_quat_near((a * b) * c, a * (b * c), 1e-13);
    EXPECT_NEAR(norm(a * b), norm(a) * norm(b), 1e-13);
    expect_quat_near(conj(a * b), conj(b) * conj(a), 1e-14);
  }
}

TEST(Quaternion, TimesConjugateIsNormSquared) {
  CounterRng rng(12, StreamId::lattice_jitter, 0);
  for (int t = 0; t < 200; ++t) {
    const Quat q = random_quat(rng, 2.5);
    const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    expect_quat_near(q * conj(q), Quat{n2, 0, 0, 0}, 1e-13);
    expect_quat_near(conj(q) * q, Quat{n2, 0, 0, 0}, 1e-13);
    EXPECT_NEAR(norm2(q), n2, 1e-14);
    EXPECT_NEAR(norm(normalised(q)), 1.0, 1e-15);
  }
  EXPECT_EQ(normalised(Quat{}), Quat{});
}

TEST(Quaternion, RotationMatchesSandwichAndMatrixAndKeepsLengths) {
  CounterRng rng(13, StreamId::lattice_jitter, 0);
  for (int t = 0; t < 200; ++t) {
    const Quat q = normalised(random_quat(rng));
    const Vec3 v = random_vec(rng);
    const Vec3 sandwich = (q * Quat::pure(v) * conj(q)).vec();
    const Vec3 r = rotate(q, v);
    expect_vec_near(r, sandwich, 1e-13);
    expect_vec_near(r, mat_vec(to_rotation_matrix(q), v), 1e-13);
    EXPECT_NEAR(norm(r), norm(v), 1e-13);
    expect_vec_near(rotate_inverse(q, r), v, 1e-13);
    // A rotation matrix: orthonormal columns, determinant +1.
    const Mat3 m = to_rotation_matrix(q);
    const Vec3 c0{m(0, 0), m(1, 0), m(2, 0)}, c1{m(0, 1), m(1, 1), m(2, 1)},
        c2{m(0, 2), m(1, 2), m(2, 2)};
    EXPECT_NEAR(dot(c0, c1), 0.0, 1e-14);
    EXPECT_NEAR(dot(cross(c0, c1), c2), 1.0, 1e-14);
    // Composition: rotating by b then a is rotating by a * b.
    const Quat b = normalised(random_quat(rng));
    expect_vec_near(rotate(q * b, v), rotate(q, rotate(b, v)), 1e-13);
  }
}

TEST(Quaternion, QuarterTurnAboutZMapsXToY) {
  // Right-handed convention, checked on numbers rather than against another formula.
  const Quat q = from_axis_angle({0, 0, 2}, std::numbers::pi / 2);
  expect_vec_near(rotate(q, {1, 0, 0}), {0, 1, 0}, 1e-15);
  expect_vec_near(rotate(q, {0, 1, 0}), {-1, 0, 0}, 1e-15);
  expect_vec_near(rotate_inverse(q, {1, 0, 0}), {0, -1, 0}, 1e-15);
  const Mat3 m = to_rotation_matrix(q);
  EXPECT_NEAR(m(1, 0), 1.0, 1e-15);  // column 0 = image of body x
  EXPECT_NEAR(m(0, 1), -1.0, 1e-15);
}

TEST(Quaternion, AxisAngleRoundTrip) {
  CounterRng rng(14, StreamId::lattice_jitter, 0);
  for (int t = 0; t < 200; ++t) {
    const Vec3 axis = random_vec(rng);
    const double angle = std::numbers::pi * rng.uniform();  // [0, pi)
    const Quat q = from_axis_angle(axis, angle);
    EXPECT_NEAR(norm(q), 1.0, 1e-15);
    const AxisAngle back = to_axis_angle(q);
    EXPECT_NEAR(back.angle, angle, 1e-12);
    expect_vec_near(back.axis, axis / norm(axis), 1e-10);
    // The rotation leaves its axis fixed and turns a perpendicular vector by angle.
    expect_vec_near(rotate(q, axis), axis, 1e-13);
    const Vec3 perp = cross(axis, Vec3{0.3, -0.7, 0.2});
    EXPECT_NEAR(dot(rotate(q, perp), perp) / norm2(perp), std::cos(angle), 1e-13);
  }
  // An angle beyond pi comes back as 2 pi - angle about the flipped axis.
  const AxisAngle big = to_axis_angle(from_axis_angle({1, 0, 0}, 1.5 * std::numbers::pi));
  EXPECT_NEAR(big.angle, 0.5 * std::numbers::pi, 1e-14);
  expect_vec_near(big.axis, {-1, 0, 0}, 1e-14);
  EXPECT_EQ(to_axis_angle(Quat::identity()).angle, 0.0);
}

TEST(Quaternion, RotationMatrixRoundTrip) {
  CounterRng rng(15, StreamId::lattice_jitter, 0);
  for (int t = 0; t < 500; ++t) {
    Quat q = normalised(random_quat(rng));
    if (q.w < 0) q = -q;
    expect_quat_near(from_rotation_matrix(to_rotation_matrix(q)), q, 1e-13);
  }
  // Half turns (trace -1) take the branches that do not divide by w.
  for (const Vec3& axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 1, 0}}) {
    const Quat q = from_axis_angle(axis, std::numbers::pi);
    const Quat back = from_rotation_matrix(to_rotation_matrix(q));
    EXPECT_NEAR(std::abs(dot(back, q)), 1.0, 1e-14);  // q or -q
  }
}

TEST(Quaternion, NoSquishMatrices) {
  CounterRng rng(16, StreamId::lattice_jitter, 0);
  const Quat e[3] = {{0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (int t = 0; t < 100; ++t) {
    const Quat q = random_quat(rng, 1.5);
    const Vec3 l = random_vec(rng);
    // S(q)^T S(q) = |q|^2: the momentum maps back to L_body.
    const Quat p = conjugate_momentum(q, l);
    const Quat back = s_transpose_times(q, p);
    EXPECT_NEAR(back.w, 0.0, 1e-13);
    expect_vec_near(back.vec() * (0.5 / norm2(q)), l, 1e-13);
    for (int k = 1; k <= 3; ++k) {
      const Quat pk = permute(k, q);
      expect_quat_near(pk, q * e[k - 1], 0.0);
      EXPECT_NEAR(dot(pk, q), 0.0, 1e-14);                        // P_k q is orthogonal to q
      EXPECT_NEAR(norm2(pk), norm2(q), 1e-14);                    // and as long
      expect_quat_near(permute(k, pk), -q, 0.0);                  // P_k^2 = -1
      EXPECT_NEAR(dot(p, pk), 2.0 * norm2(q) * l[k - 1], 1e-12);  // p . P_k q = 2 |q|^2 L_k
    }
  }
  // Explicit entries of Miller et al.: P_1 q = (-q1, q0, q3, -q2).
  EXPECT_EQ(permute(1, Quat{1, 2, 3, 4}), (Quat{-2, 1, 4, -3}));
  EXPECT_EQ(permute(2, Quat{1, 2, 3, 4}), (Quat{-3, -4, 1, 2}));
  EXPECT_EQ(permute(3, Quat{1, 2, 3, 4}), (Quat{-4, 3, -2, 1}));
}
