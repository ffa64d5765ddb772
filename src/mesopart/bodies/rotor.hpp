// Rotor: the rotational half of a rigid-body integrator, as pure functions on one body's
// orientation q and conjugate momentum p: the NO_SQUISH symplectic free-rotation splitting
// (Miller, Stuart, Ward, Nemirovskii, JCP 116, 8649 (2002)), torque kicks and observables.
#pragma once
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

// Conventions (all functions below):
//  - q is a unit quaternion mapping body to space: r_space = rotate(q, r_body). The body frame
//    is the principal frame (Shape's body frame), so the inertia tensor there is
//    diag(principal_moments) = diag(I1, I2, I3).
//  - p is the 4-momentum conjugate to q, p = 2 S(q) (0, L_body) = 2 q * (0, L_body), where
//    L_body = rotate_inverse(q, L_space) is the angular momentum in the body frame. p is the
//    state (not L_body) because the free-rotation maps are exact, norm-preserving rotations
//    in the (q, p) space; L_body, omega and the energy are derived from it.
//  - Torque is given about the centre of mass, either in the body frame (torque_kick_body)
//    or in the space frame (torque_kick_space, the natural one for sum (r_i - r_com) x f_i
//    with space-frame forces). Positive torque about an axis spins the body right-handedly.
//  - One step of the rotational part of velocity Verlet is
//      torque_kick(dt/2); no_squish_free_rotation(dt); [new forces, torque]; torque_kick(dt/2).

/// One rigid body's rotational state.
struct RotorState {
  Quat q = Quat::identity();  // orientation, body -> space
  Quat p;                     // conjugate momentum 2 q * (0, L_body)
};

/// The state of a body with orientation q and space-frame angular momentum L_space.
RotorState rotor_state_from_space_angular_momentum(const Quat& q, const Vec3& angular_momentum);
/// The state of a body with orientation q and body-frame angular momentum L_body.
RotorState rotor_state_from_body_angular_momentum(const Quat& q, const Vec3& angular_momentum);
/// The state of a body with orientation q turning with body-frame angular velocity omega:
/// L_body = (I1 omega_1, I2 omega_2, I3 omega_3).
RotorState rotor_state_from_body_angular_velocity(const Quat& q, const Vec3& omega_body,
                                                  const Vec3& principal_moments);

/// L_body = vec(S(q)^T p) / (2 |q|^2).
Vec3 body_angular_momentum(const RotorState& state);
/// L_space = rotate(q, L_body): conserved by no_squish_free_rotation to round-off.
Vec3 space_angular_momentum(const RotorState& state);
/// omega_k = L_k / I_k in the body frame (0 about an axis with I_k = 0).
Vec3 body_angular_velocity(const RotorState& state, const Vec3& principal_moments);
/// omega in the space frame, rotate(q, omega_body).
Vec3 space_angular_velocity(const RotorState& state, const Vec3& principal_moments);
/// sum_k L_k^2 / (2 I_k) (axes with I_k = 0 contribute nothing).
double rotational_kinetic_energy(const RotorState& state, const Vec3& principal_moments);

/// p += dt 2 S(q) (0, torque_body): L_body += dt torque_body at fixed q.
void torque_kick_body(RotorState& state, const Vec3& torque_body, double dt);
/// The same with the torque in the space frame: L_space += dt torque_space at fixed q.
void torque_kick_space(RotorState& state, const Vec3& torque_space, double dt);

/// The exact flow of the single-axis free rotor H_k = (p . P_k q)^2 / (8 I_k) for time t
/// (Miller et al. eqs. 2.19-2.20): with zeta = p . P_k q / (4 I_k) (= omega_k / 2),
///   q <- cos(zeta t) q + sin(zeta t) P_k q,   p <- cos(zeta t) p + sin(zeta t) P_k p,
/// i.e. the body turns by omega_k t about its own axis k; L_space, L_k, |q| and p . q are
/// unchanged. k = 1, 2, 3. An axis with moment 0 is skipped (the body cannot spin about it).
void no_squish_axis_rotation(RotorState& state, int k, double moment, double t);

/// The torque-free step of NO_SQUISH: `substeps` (M >= 1) repetitions, each of length
/// h = dt / M, of the symmetric sequence R3(h/2) R2(h/2) R1(h) R2(h/2) R3(h/2). Symplectic
/// and time-reversible; the energy error is bounded and O(dt^2); L_space and |q| are kept to
/// round-off (no renormalisation is done or needed).
/// Throws Error for a negative or non-finite moment or substeps < 1.
void no_squish_free_rotation(RotorState& state, const Vec3& principal_moments, double dt,
                             int substeps = 1);

}  // namespace mesopart
