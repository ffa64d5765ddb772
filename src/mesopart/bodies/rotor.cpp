#include "mesopart/bodies/rotor.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

RotorState rotor_state_from_space_angular_momentum(const Quat& q, const Vec3& angular_momentum) {
  return rotor_state_from_body_angular_momentum(q, rotate_inverse(q, angular_momentum));
}

RotorState rotor_state_from_body_angular_momentum(const Quat& q, const Vec3& angular_momentum) {
  return {q, conjugate_momentum(q, angular_momentum)};
}

RotorState rotor_state_from_body_angular_velocity(const Quat& q, const Vec3& omega_body,
                                                  const Vec3& principal_moments) {
  return rotor_state_from_body_angular_momentum(q, hadamard(omega_body, principal_moments));
}

Vec3 body_angular_momentum(const RotorState& state) {
  // S(q)^T p = |q|^2 (0, 2 L_body) when p = 2 S(q) (0, L_body): divide by |q|^2 so a q that
  // has drifted by round-off does not bias L.
  return s_transpose_times(state.q, state.p).vec() * (0.5 / norm2(state.q));
}

Vec3 space_angular_momentum(const RotorState& state) {
  return rotate(state.q, body_angular_momentum(state));
}

Vec3 body_angular_velocity(const RotorState& state, const Vec3& principal_moments) {
  const Vec3 l = body_angular_momentum(state);
  Vec3 omega;
  for (int d = 0; d < 3; ++d)
    omega[d] = principal_moments[d] > 0.0 ? l[d] / principal_moments[d] : 0.0;
  return omega;
}

Vec3 space_angular_velocity(const RotorState& state, const Vec3& principal_moments) {
  return rotate(state.q, body_angular_velocity(state, principal_moments));
}

double rotational_kinetic_energy(const RotorState& state, const Vec3& principal_moments) {
  const Vec3 l = body_angular_momentum(state);
  double energy = 0.0;
  for (int d = 0; d < 3; ++d)
    if (principal_moments[d] > 0.0) energy += 0.5 * l[d] * l[d] / principal_moments[d];
  return energy;
}

void torque_kick_body(RotorState& state, const Vec3& torque_body, double dt) {
  state.p += dt * conjugate_momentum(state.q, torque_body);
}

void torque_kick_space(RotorState& state, const Vec3& torque_space, double dt) {
  torque_kick_body(state, rotate_inverse(state.q, torque_space), dt);
}

void no_squish_axis_rotation(RotorState& state, int k, double moment, double t) {
  if (!(moment > 0.0)) return;
  const Quat pq = permute(k, state.q);
  const Quat pp = permute(k, state.p);
  const double zeta_t = dot(state.p, pq) / (4.0 * moment) * t;
  const double c = std::cos(zeta_t), s = std::sin(zeta_t);
  state.q = c * state.q + s * pq;
  state.p = c * state.p + s * pp;
}

void no_squish_free_rotation(RotorState& state, const Vec3& principal_moments, double dt,
                             int substeps) {
  for (int d = 0; d < 3; ++d) {
    if (!(principal_moments[d] >= 0.0) || !std::isfinite(principal_moments[d]))
      throw Error(fmt::format("principal moment I{} = {} is negative or not finite", d + 1,
                              principal_moments[d]),
                  "no_squish_free_rotation", "principal moments of inertia must be >= 0");
  }
  if (substeps < 1)
    throw Error(fmt::format("substeps = {} must be at least 1", substeps),
                "no_squish_free_rotation");
  const double h = dt / substeps;
  const double i1 = principal_moments.x, i2 = principal_moments.y, i3 = principal_moments.z;
  for (int m = 0; m < substeps; ++m) {
    no_squish_axis_rotation(state, 3, i3, 0.5 * h);
    no_squish_axis_rotation(state, 2, i2, 0.5 * h);
    no_squish_axis_rotation(state, 1, i1, h);
    no_squish_axis_rotation(state, 2, i2, 0.5 * h);
    no_squish_axis_rotation(state, 3, i3, 0.5 * h);
  }
}

}  // namespace mesopart
