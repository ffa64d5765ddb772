// Quat: a quaternion (w; x, y, z) for rigid-body orientations, with the Hamilton product,
// rotations of Vec3 between body and space frames, rotation matrices, axis-angle, and the
// 4x4 products S(q) v and P_k q of the NO_SQUISH integrator (Miller et al., JCP 116, 8649 (2002)).
#pragma once
#include <cmath>

#include "mesopart/core/mat3.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

/// Quaternion q = w + x i + y j + z k. Orientation convention (used everywhere): a unit q maps
/// body-frame vectors to the space frame, r_space = q (0, r_body) conj(q). All members default
/// to zero (the zero quaternion, handy for momenta); Quat::identity() is the unrotated body.
struct Quat {
  double w = 0.0, x = 0.0, y = 0.0, z = 0.0;

  static constexpr Quat identity() { return {1.0, 0.0, 0.0, 0.0}; }
  /// The pure quaternion (0, v).
  static constexpr Quat pure(const Vec3& v) { return {0.0, v.x, v.y, v.z}; }
  /// The vector part (x, y, z).
  constexpr Vec3 vec() const { return {x, y, z}; }

  constexpr Quat& operator+=(const Quat& o) {
    w += o.w;
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Quat& operator-=(const Quat& o) {
    w -= o.w;
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Quat& operator*=(double s) {
    w *= s;
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr bool operator==(const Quat&, const Quat&) = default;
};

constexpr Quat operator+(Quat a, const Quat& b) {
  return a += b;
}
constexpr Quat operator-(Quat a, const Quat& b) {
  return a -= b;
}
constexpr Quat operator-(const Quat& a) {
  return {-a.w, -a.x, -a.y, -a.z};
}
constexpr Quat operator*(Quat a, double s) {
  return a *= s;
}
constexpr Quat operator*(double s, Quat a) {
  return a *= s;
}

/// Hamilton product: (a0, a) (b0, b) = (a0 b0 - a.b, a0 b + b0 a + a x b).
constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

constexpr Quat conj(const Quat& q) {
  return {q.w, -q.x, -q.y, -q.z};
}
/// Euclidean dot product of the four components.
constexpr double dot(const Quat& a, const Quat& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr double norm2(const Quat& q) {
  return dot(q, q);
}
inline double norm(const Quat& q) {
  return std::sqrt(norm2(q));
}
/// q / |q|. The zero quaternion has no direction: it is returned unchanged.
inline Quat normalised(const Quat& q) {
  const double n = norm(q);
  return n > 0.0 ? q * (1.0 / n) : q;
}

/// Body -> space: q (0, v) conj(q) for a unit q, evaluated as v + 2 w (u x v) + 2 u x (u x v)
/// with u the vector part (no normalisation: a non-unit q also scales and shears).
constexpr Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u = q.vec();
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
/// Space -> body: conj(q) (0, v) q, the inverse of rotate for a unit q.
constexpr Vec3 rotate_inverse(const Quat& q, const Vec3& v) {
  return rotate(conj(q), v);
}

/// The rotation matrix R of a unit q: r_space = R r_body, so R's columns are the body axes
/// written in the space frame (the same convention as Shape::input_frame_axes).
constexpr Mat3 to_rotation_matrix(const Quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  return Mat3{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
               2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
               2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
}

/// R v for a row-major Mat3 (Mat3 itself has no matrix-vector product).
constexpr Vec3 mat_vec(const Mat3& r, const Vec3& v) {
  return {r(0, 0) * v.x + r(0, 1) * v.y + r(0, 2) * v.z,
          r(1, 0) * v.x + r(1, 1) * v.y + r(1, 2) * v.z,
          r(2, 0) * v.x + r(2, 1) * v.y + r(2, 2) * v.z};
}

/// The unit quaternion of a proper rotation matrix (r_space = R r_body), by Shepperd's method:
/// the largest of w^2, x^2, y^2, z^2 is taken from the diagonal so no square root is of a
/// small number. Sign is fixed to w >= 0 (q and -q are the same rotation).
inline Quat from_rotation_matrix(const Mat3& r) {
  const double tr = r.trace();
  Quat q;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4 w
    q = {0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s};
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));  // 4 x
    q = {(r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s};
  } else if (r(1, 1) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) + r(1, 1) - r(2, 2));  // 4 y
    q = {(r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 - r(0, 0) - r(1, 1) + r(2, 2));  // 4 z
    q = {(r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s};
  }
  if (q.w < 0.0) q = -q;
  return normalised(q);
}

/// Rotation by `angle` (radians, right-handed) about `axis` (any length > 0; normalised here):
/// (cos(angle/2), sin(angle/2) axis/|axis|). A zero axis gives the identity.
inline Quat from_axis_angle(const Vec3& axis, double angle) {
  const double n = norm(axis);
  if (n == 0.0) return Quat::identity();
  const double s = std::sin(0.5 * angle) / n;
  return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
}

struct AxisAngle {
  Vec3 axis{0.0, 0.0, 1.0};  // unit
  double angle = 0.0;        // radians in [0, pi]
};

/// Inverse of from_axis_angle for a unit q: the axis is flipped so that angle lies in [0, pi].
/// The identity gives angle 0 about z.
inline AxisAngle to_axis_angle(const Quat& q) {
  const Quat h = q.w < 0.0 ? -q : q;  // same rotation, angle <= pi
  const double s = norm(h.vec());
  if (s == 0.0) return {};
  return {h.vec() / s, 2.0 * std::atan2(s, h.w)};
}

// NO_SQUISH 4x4 products (Miller et al. 2002, eqs. 2.5-2.12). S(q) is the matrix of left
// multiplication by q, so S(q) v = q * v and S(q)^T v = conj(q) * v; writing them as quaternion
// products avoids building 4x4 matrices.

/// S(q) (0, v) = q * (0, v).
constexpr Quat s_times_pure(const Quat& q, const Vec3& v) {
  return q * Quat::pure(v);
}
/// S(q)^T p = conj(q) * p (for a unit q the inverse of S(q)).
constexpr Quat s_transpose_times(const Quat& q, const Quat& p) {
  return conj(q) * p;
}

/// The momentum conjugate to q: p = 2 S(q) (0, L_body), L_body the body-frame angular
/// momentum. The inverse is L_body = vec(S(q)^T p) / (2 |q|^2).
constexpr Quat conjugate_momentum(const Quat& q, const Vec3& angular_momentum_body) {
  return 2.0 * s_times_pure(q, angular_momentum_body);
}

/// The permutation P_k q = q * e_k of Miller et al. (k = 1, 2, 3 for body axes x, y, z;
/// e_1 = (0, 1, 0, 0), ...): P_1 q = (-x, w, z, -y), P_2 q = (-y, -z, w, x),
/// P_3 q = (-z, y, -x, w). Any other k gives the zero quaternion.
constexpr Quat permute(int k, const Quat& q) {
  switch (k) {
    case 1:
      return {-q.x, q.w, q.z, -q.y};
    case 2:
      return {-q.y, -q.z, q.w, q.x};
    case 3:
      return {-q.z, q.y, -q.x, q.w};
    default:
      return {};
  }
}

}  // namespace mesopart
