// Orientational order of rigid bodies from their orientations alone (no Simulation): the nematic
// Q tensor with S2 and director (rods), the cubatic order parameter P4 (cubes), and the
// orientation autocorrelation <P_l(u(0) . u(t))>. Pure functions, so they run the same on a
// live run and on a saved trajectory.
#pragma once
#include <vector>

#include "mesopart/core/mat3.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

/// Nematic order: Q = (1/N) sum_i (3/2 u_i u_i^T - 1/2 I) (traceless, symmetric), S2 its largest
/// eigenvalue (1 for perfect alignment, O(1/sqrt N) for isotropic axes, 1/4 for axes uniform in
/// a plane) and the director its unit eigenvector (sign arbitrary: u and -u are the same rod).
struct NematicOrder {
  double s2 = 0.0;
  Vec3 director{0.0, 0.0, 1.0};
  Mat3 q_tensor;
};

/// Axes need not be unit length (each is normalised); a zero axis or an empty list throws Error.
NematicOrder nematic_order(const std::vector<Vec3>& axes);
/// The same with u_i = body axis `body_axis` (0 = x, 1 = y, 2 = z) of each orientation, taken to
/// the space frame (rods: the long axis). Quaternions are normalised first.
NematicOrder nematic_order(const std::vector<Quat>& orientations, int body_axis);

/// Cubatic order (Duncan et al.; John & Escobedo; Agarwal & Escobedo):
///   P4 = max_{|n|=1} (1/(14 N)) sum_i sum_k (35 (u_ik.n)^4 - 30 (u_ik.n)^2 + 3),
/// u_ik the three space-frame body axes of cube i. `direction` is the maximising n (one of the
/// equivalent cubatic axes, sign arbitrary).
struct CubaticOrder {
  double p4 = 0.0;
  Vec3 direction{0.0, 0.0, 1.0};
};

/// Method: since sum_k (u_ik.n)^2 = 1 for an orthonormal frame, the sum is (5/2) g(n) - 3/2 with
/// g(n) = T_abcd n_a n_b n_c n_d and T = (1/N) sum_ik u u u u, the fourth-rank orientation tensor,
/// built once in O(N). g is convex in n, so the power step n <- grad g / |grad g| never decreases
/// it; it is run a fixed number of times from a fixed set of starts (a Fibonacci set of 256
/// directions on the half sphere plus the body axes of the first 8 bodies), and the best end
/// point is kept. Deterministic; costs O(N) plus a constant. Empty input throws Error.
CubaticOrder cubatic_order_and_direction(const std::vector<Quat>& orientations);
/// cubatic_order_and_direction(orientations).p4: 1 for aligned cubes (whatever their common
/// rotation and any 90-degree body rotations), ~O(1/sqrt N) for random orientations.
double cubatic_order(const std::vector<Quat>& orientations);

/// (1/N) sum_i P_l(u_i(0) . u_i(t)), u_i = space-frame body axis `body_axis` (0, 1, 2) of body i
/// in q0 and qt (same bodies in the same order), l = legendre_order: 1 gives <cos theta>,
/// 2 gives <(3 cos^2 theta - 1)/2>. Sizes must match and be non-empty, l must be 1 or 2.
double orientation_autocorrelation(const std::vector<Quat>& q0, const std::vector<Quat>& qt,
                                   int body_axis, int legendre_order);

}  // namespace mesopart
