#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesopart/bodies/rotor.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/quaternion.hpp"

using namespace mesopart;

namespace {

const Vec3 kAsymmetric{1.0, 2.0, 3.0};
const Vec3 kGenericBodyL{0.6, 1.0, 0.8};

Quat generic_orientation() {
  return from_axis_angle({1.0, -2.0, 0.5}, 0.9);
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

/// q and -q are one orientation: compare rotations, not components.
double orientation_distance(const Quat& a, const Quat& b) {
  return std::min(norm(a - b), norm(a + b));
}

struct FreeTopRun {
  double max_energy_error = 0.0;   // relative
  double max_space_l_error = 0.0;  // |L_space(t) - L_space(0)| / |L|
  double max_norm_error = 0.0;     // | |q| - 1 |
  double body_l1_range = 0.0;      // max - min of L_body.x: the top must really tumble
};

FreeTopRun run_free_top(double dt, double total_time, int substeps = 1) {
  RotorState s = rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
  const double e0 = rotational_kinetic_energy(s, kAsymmetric);
  const Vec3 l0 = space_angular_momentum(s);
  const int steps = static_cast<int>(std::lround(total_time / dt));
  FreeTopRun r;
  double l1_min = 1e300, l1_max = -1e300;
  for (int n = 0; n < steps; ++n) {
    no_squish_free_rotation(s, kAsymmetric, dt, substeps);
    r.max_energy_error =
        std::max(r.max_energy_error, std::abs(rotational_kinetic_energy(s, kAsymmetric) - e0) / e0);
    r.max_space_l_error =
        std::max(r.max_space_l_error, norm(space_angular_momentum(s) - l0) / norm(l0));
    r.max_norm_error = std::max(r.max_norm_error, std::abs(norm(s.q) - 1.0));
    const double l1 = body_angular_momentum(s).x;
    l1_min = std::min(l1_min, l1);
    l1_max = std::max(l1_max, l1);
  }
  r.body_l1_range = l1_max - l1_min;
  return r;
}

}  // namespace

TEST(Rotor, StateRoundTripsAngularMomentumAndEnergy) {
  const Quat q = generic_orientation();
  const RotorState s = rotor_state_from_body_angular_momentum(q, kGenericBodyL);
  expect_vec_near(body_angular_momentum(s), kGenericBodyL, 1e-15);
  expect_vec_near(space_angular_momentum(s), rotate(q, kGenericBodyL), 1e-15);
  const RotorState t = rotor_state_from_space_angular_momentum(q, {0.3, -1.2, 0.4});
  expect_vec_near(space_angular_momentum(t), {0.3, -1.2, 0.4}, 1e-15);
  expect_vec_near(body_angular_velocity(s, kAsymmetric), {0.6, 0.5, 0.8 / 3.0}, 1e-15);
  expect_vec_near(space_angular_velocity(s, kAsymmetric), rotate(q, {0.6, 0.5, 0.8 / 3.0}), 1e-15);
  EXPECT_NEAR(rotational_kinetic_energy(s, kAsymmetric), 0.18 + 0.25 + 0.64 / 6.0, 1e-15);
  const RotorState u =
      rotor_state_from_body_angular_velocity(q, {0.6, 0.5, 0.8 / 3.0}, kAsymmetric);
  expect_vec_near(body_angular_momentum(u), kGenericBodyL, 1e-15);
}

TEST(Rotor, AsymmetricTopConservesEnergyAngularMomentumAndNorm) {
  // omega ~ 0.5: a rotation period ~ 12, so 300 time units are ~25 periods.
  const FreeTopRun coarse = run_free_top(0.02, 300.0);
  const FreeTopRun fine = run_free_top(0.01, 300.0);
  EXPECT_GT(coarse.body_l1_range, 0.2);      // the body-frame L really moves (by 0.4 here)
  EXPECT_LT(coarse.max_energy_error, 5e-5);  // 2.3e-5 measured
  EXPECT_GT(coarse.max_energy_error, 1e-6);  // not exact: the dt^2 ratio below means something
  const double ratio = coarse.max_energy_error / fine.max_energy_error;
  EXPECT_GT(ratio, 3.2);
  EXPECT_LT(ratio, 4.8);
  EXPECT_LT(coarse.max_space_l_error, 1e-12);
  EXPECT_LT(fine.max_space_l_error, 1e-12);
  EXPECT_LT(coarse.max_norm_error, 1e-12);
  EXPECT_LT(fine.max_norm_error, 1e-12);
}

TEST(Rotor, SubstepsEqualRepeatedShortSteps) {
  RotorState a = rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
  RotorState b = a;
  no_squish_free_rotation(a, kAsymmetric, 0.2, 4);
  for (int m = 0; m < 4; ++m) no_squish_free_rotation(b, kAsymmetric, 0.05);
  EXPECT_LT(norm(a.q - b.q), 1e-15);
  EXPECT_LT(norm(a.p - b.p), 1e-15);
  // And sub-stepping cuts the energy error by M^2.
  const double one = run_free_top(0.04, 100.0, 1).max_energy_error;
  const double two = run_free_top(0.04, 100.0, 2).max_energy_error;
  EXPECT_GT(one / two, 3.2);
  EXPECT_LT(one / two, 4.8);
}

TEST(Rotor, FreeRotationIsTimeReversible) {
  const RotorState start =
      rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
  RotorState s = start;
  for (int n = 0; n < 100; ++n) no_squish_free_rotation(s, kAsymmetric, 0.05);
  EXPECT_GT(norm(s.q - start.q), 0.1);
  for (int n = 0; n < 100; ++n) no_squish_free_rotation(s, kAsymmetric, -0.05);
  EXPECT_LT(norm(s.q - start.q), 1e-13);
  EXPECT_LT(norm(s.p - start.p), 1e-13);
}

TEST(Rotor, AsymmetricTopFollowsEulerEquations) {
  // Reference: RK4 on dL_body/dt = L_body x omega, dq/dt = q (0, omega) / 2 with a tiny step.
  struct Deriv {
    Quat dq;
    Vec3 dl;
  };
  const auto deriv = [](const Quat& q, const Vec3& l) {
    const Vec3 omega{l.x / kAsymmetric.x, l.y / kAsymmetric.y, l.z / kAsymmetric.z};
    return Deriv{0.5 * (q * Quat::pure(omega)), cross(l, omega)};
  };
  const double total_time = 4.0;
  Quat q = generic_orientation();
  Vec3 l = kGenericBodyL;
  const double h = 1e-4;
  for (int n = 0; n < static_cast<int>(std::lround(total_time / h)); ++n) {
    const Deriv k1 = deriv(q, l);
    const Deriv k2 = deriv(q + 0.5 * h * k1.dq, l + 0.5 * h * k1.dl);
    const Deriv k3 = deriv(q + 0.5 * h * k2.dq, l + 0.5 * h * k2.dl);
    const Deriv k4 = deriv(q + h * k3.dq, l + h * k3.dl);
    q += (h / 6.0) * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    l += (h / 6.0) * (k1.dl + 2.0 * k2.dl + 2.0 * k3.dl + k4.dl);
  }
  const auto error_at = [&](double dt) {
    RotorState s = rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
    for (int n = 0; n < static_cast<int>(std::lround(total_time / dt)); ++n)
      no_squish_free_rotation(s, kAsymmetric, dt);
    return orientation_distance(s.q, q) + norm(body_angular_momentum(s) - l);
  };
  const double coarse = error_at(0.004), fine = error_at(0.002);
  EXPECT_LT(coarse, 1e-5);        // 2.8e-6 measured
  EXPECT_GT(coarse / fine, 3.2);  // second order in the trajectory too
  EXPECT_LT(coarse / fine, 4.8);
}

TEST(Rotor, SymmetricTopPrecessesAtAnalyticRates) {
  // I1 = I2: in the body frame (L1, L2) turns about axis 3 at Omega_b = (I3 - I1)/I1 * omega_3
  // (counter-clockwise for I3 > I1); in space the symmetry axis turns about L at |L| / I1.
  const Vec3 moments{1.0, 1.0, 2.5};
  const Vec3 l_body{0.6, 0.0, 1.2};
  const Quat q0 = generic_orientation();
  RotorState s = rotor_state_from_body_angular_momentum(q0, l_body);
  const Vec3 l_space = space_angular_momentum(s);
  const double omega_body_precession = (moments.z - moments.x) / moments.x * (l_body.z / moments.z);
  const double omega_space_precession = norm(l_space) / moments.x;
  const double dt = 0.002, total_time = 20.0;  // ~2.3 body and ~4.3 space precession turns
  const int steps = static_cast<int>(std::lround(total_time / dt));
  for (int n = 0; n < steps; ++n) no_squish_free_rotation(s, moments, dt);
  const double t = steps * dt;
  const double phase = omega_body_precession * t;
  expect_vec_near(body_angular_momentum(s), {0.6 * std::cos(phase), 0.6 * std::sin(phase), 1.2},
                  1e-5);
  const Vec3 axis_expected =
      rotate(from_axis_angle(l_space, omega_space_precession * t), rotate(q0, {0, 0, 1}));
  expect_vec_near(rotate(s.q, {0, 0, 1}), axis_expected, 1e-5);
}

TEST(Rotor, SpinAboutAPrincipalAxisStaysOnIt) {
  for (int k = 1; k <= 3; ++k) {  // k = 2 is the unstable intermediate axis
    Vec3 axis;
    axis[k - 1] = 1.0;
    const Quat q0 = generic_orientation();
    RotorState s = rotor_state_from_body_angular_momentum(q0, 1.5 * axis);
    const double omega = 1.5 / kAsymmetric[k - 1];
    const double dt = 0.01;
    const int steps = 1000;
    for (int n = 0; n < steps; ++n) no_squish_free_rotation(s, kAsymmetric, dt);
    expect_vec_near(body_angular_momentum(s), 1.5 * axis, 1e-11);
    // The exact motion, q(t) = q0 exp(e_k omega t / 2): NO_SQUISH is exact here.
    const Quat exact = q0 * from_axis_angle(axis, omega * steps * dt);
    EXPECT_LT(orientation_distance(s.q, exact), 1e-11) << "axis " << k;
  }
}

TEST(Rotor, ConstantBodyTorqueAboutPrincipalAxisSpinsUpLinearly) {
  for (int k = 1; k <= 3; ++k) {
    Vec3 axis;
    axis[k - 1] = 1.0;
    const double torque = 0.3, omega0 = 0.2, moment = kAsymmetric[k - 1], dt = 0.01;
    const Quat q0 = generic_orientation();
    RotorState s = rotor_state_from_body_angular_velocity(q0, omega0 * axis, kAsymmetric);
    const int steps = 500;
    for (int n = 0; n < steps; ++n) {
      torque_kick_body(s, torque * axis, 0.5 * dt);
      no_squish_free_rotation(s, kAsymmetric, dt);
      torque_kick_body(s, torque * axis, 0.5 * dt);
    }
    const double t = steps * dt;
    expect_vec_near(body_angular_velocity(s, kAsymmetric), (omega0 + torque * t / moment) * axis,
                    1e-12);
    // Leapfrog is exact for a constant torque: angle = omega0 t + torque t^2 / (2 I).
    const double angle = omega0 * t + 0.5 * torque * t * t / moment;
    EXPECT_LT(orientation_distance(s.q, q0 * from_axis_angle(axis, angle)), 1e-11) << "axis " << k;
  }
}

TEST(Rotor, SpaceTorqueKickAddsToSpaceAngularMomentum) {
  RotorState s = rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
  const Vec3 l0 = space_angular_momentum(s);
  const Vec3 torque{0.4, -0.1, 0.7};
  torque_kick_space(s, torque, 0.25);
  expect_vec_near(space_angular_momentum(s), l0 + 0.25 * torque, 1e-15);
  // The body-frame kick is the same kick seen from the body.
  RotorState b = rotor_state_from_body_angular_momentum(generic_orientation(), kGenericBodyL);
  torque_kick_body(b, rotate_inverse(b.q, torque), 0.25);
  EXPECT_LT(norm(b.p - s.p), 1e-15);
}

TEST(Rotor, ZeroMomentAxisIsSkippedAndBadInputThrows) {
  // A linear body (I3 = 0) spinning about axis 1 behaves like any rotor about that axis.
  const Vec3 linear{2.0, 2.0, 0.0};
  RotorState s = rotor_state_from_body_angular_momentum(Quat::identity(), {1.0, 0.0, 0.0});
  for (int n = 0; n < 100; ++n) no_squish_free_rotation(s, linear, 0.01);
  EXPECT_LT(orientation_distance(s.q, from_axis_angle({1, 0, 0}, 0.5)), 1e-13);
  EXPECT_NEAR(rotational_kinetic_energy(s, linear), 0.25, 1e-15);
  EXPECT_THROW(no_squish_free_rotation(s, {1.0, -1.0, 1.0}, 0.01), Error);
  EXPECT_THROW(no_squish_free_rotation(s, {1.0, 1.0, std::nan("")}, 0.01), Error);
  EXPECT_THROW(no_squish_free_rotation(s, {1.0, 1.0, INFINITY}, 0.01), Error);
  EXPECT_THROW(no_squish_free_rotation(s, kAsymmetric, 0.01, 0), Error);
}
