// Contact laws of frictional elastic spheres (DEM): the materials, the per-pair constants and
// one contact's normal and tangential force from its overlap, relative velocity and tangential
// history. The law itself is written once, in contact_law.hpp, as templates over the number
// type; contact_force() here is its scalar instance (sphere-wall contacts, the batch kernel's
// reference twin, the tests) and contact_batch_kernel.hpp its 4-lane instance (sphere-sphere
// contacts). docs/input-reference.md ("Contact laws") gives the equations.
//
// Conventions: n points from j to i (n = (x_i - x_j)/|x_i - x_j|; for a wall, the wall's
// normal into the domain), overlap delta = r_i + r_j - |x_i - x_j| > 0, v_n = (v_i - v_j).n
// (< 0 while approaching; d(delta)/dt = -v_n), v_t the tangential relative velocity of i
// against j at the contact point. The force on i is F = f_n n + f_t; on j it is -F.
//
// Normal laws (per contact, with effective radius R*, mass m*, modulus E*):
//   hooke: f_n = k_n delta - gamma_n v_n,  gamma_n = D sqrt(k_n m*)
//   hertz: f_n = (4/3) E* sqrt(R*) delta^(3/2) - gamma_n v_n,  gamma_n = D sqrt(S_n m*),
//          S_n = 2 E* sqrt(R* delta)  (Tsuji et al. 1992: e independent of impact speed)
//   hkk:   f_n = (4/3) E* sqrt(R*) (delta^(3/2) + (3/2) A sqrt(delta) d(delta)/dt)
//          (Kuwabara & Kono 1987, Brilliantov et al. 1996: A is a dissipative time; the
//          restitution falls with impact speed as 1 - c (A ...) v^(1/5) + ...)
// D is the damping that gives the restitution e of the material pair (restitution_damping.hpp).
// By default (limit_damping) f_n is clamped at 0: dry contacts never pull as the spheres part,
// and D is calibrated for that; limit_damping = false lets the damping attract (LAMMPS's
// default) with the closed-form D.
//
// Tangential (history xi: the elastic elongation of the tangential spring, rotated with the
// contact):
//   linear:  k_t = kt_over_kn k_n (hooke) or kt_over_kn times the current normal stiffness;
//   mindlin: k_t = 8 G* a, a = sqrt(R* delta) (Mindlin 1949, no-slip stiffness);
//   gamma_t = D sqrt(k_t m*) (none for hkk or with tangential_damping = false).
//   Trial: xi* = xi (rotated) + v_t dt, f* = -k_t xi* - gamma_t v_t.
//   Stick, |f*| <= mu_s f_n: f_t = f*, xi = xi*.
//   Slide, |f*| >  mu_s f_n: f_t = mu_k f_n f*/|f*| and xi = -f_t / k_t: the spring alone
//   carries the friction force and the dashpot is off while the contact slides. So in gross
//   sliding |f_t| = mu_k f_n exactly and f_t opposes v_t at every step (the stored elongation
//   points along the slip; LAMMPS and LIGGGHTS store -(f_t + gamma_t v_t)/k_t instead, which
//   at large slip points against it and lets friction push along the slip). In general f_t
//   opposes the slider's own displacement (xi* - xi): while the normal force falls, a loaded
//   spring may let go faster than the contact points move back, and then f_t can point along
//   v_t for a few steps (Mindlin's unloading micro-slip).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "mesopart/core/error.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

enum class NormalModel { hooke, hertz, hkk };
enum class TangentialModel { none, linear, mindlin };

/// A granular material (per species or per wall).
struct GranularMaterial {
  double young = 0.0;        ///< Young's modulus E (> 0)
  double poisson = 0.3;      ///< Poisson ratio nu, in (-1, 0.5)
  double restitution = 1.0;  ///< coefficient of restitution e, in (0, 1] (hooke, hertz)
  double mu_s = 0.0;         ///< static friction coefficient (>= 0)
  double mu_k = 0.0;         ///< kinetic friction coefficient (0 <= mu_k <= mu_s)
  double hkk_a = 0.0;        ///< Kuwabara-Kono dissipative time A (>= 0; hkk only)

  double shear_modulus() const { return young / (2.0 * (1.0 + poisson)); }
  /// Throws Error naming `where` and the key for values outside the ranges above.
  void validate(const std::string& where) const;
};

/// The contact law choice and its global constants.
struct ContactSettings {
  NormalModel normal = NormalModel::hertz;
  TangentialModel tangential = TangentialModel::mindlin;
  double kn = 0.0;             ///< hooke: normal stiffness (force / length, > 0)
  double kt_over_kn = 2.0 / 7.0;  ///< linear tangential law: k_t / k_n
  bool tangential_damping = true;
  /// Clamp f_n >= 0: dry contacts never pull. The default; `false` lets the damping
  /// attract at the end of a contact, as LAMMPS does by default.
  bool limit_damping = true;
};

/// Constants of one material pair (precomputed once per pair of species, or species-wall).
struct ContactPairConstants {
  double e_star = 0.0;  ///< 1 / ((1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j)
  double g_star = 0.0;  ///< 1 / ((2 - nu_i)/G_i + (2 - nu_j)/G_j)
  double zeta = 0.0;    ///< hooke damping ratio from e
  double beta = 0.0;    ///< hertz damping factor ln e / sqrt(ln^2 e + pi^2) (<= 0)
  double mu_s = 0.0, mu_k = 0.0;
  double hkk_a = 0.0;
  double restitution = 1.0;
  double sqrt_mindlin_kt_over_hertz_kn = 0.0;  ///< sqrt(4 G* / E*)
};

/// Pair values by the standard rules: E*, G* as above; e, mu_s, mu_k, A by arithmetic mean
/// (identical materials keep their own values).
inline ContactPairConstants combine_materials(const GranularMaterial& a, const GranularMaterial& b) {
  ContactPairConstants c;
  c.e_star = 1.0 / ((1.0 - a.poisson * a.poisson) / a.young +
                    (1.0 - b.poisson * b.poisson) / b.young);
  c.g_star = 1.0 / ((2.0 - a.poisson) / a.shear_modulus() + (2.0 - b.poisson) / b.shear_modulus());
  c.restitution = 0.5 * (a.restitution + b.restitution);
  const double log_e = std::log(c.restitution);
  const double pi2 = std::numbers::pi * std::numbers::pi;
  c.zeta = -log_e / std::sqrt(pi2 + log_e * log_e);
  c.beta = log_e / std::sqrt(log_e * log_e + pi2);
  c.mu_s = 0.5 * (a.mu_s + b.mu_s);
  c.mu_k = 0.5 * (a.mu_k + b.mu_k);
  c.hkk_a = 0.5 * (a.hkk_a + b.hkk_a);
  c.sqrt_mindlin_kt_over_hertz_kn = std::sqrt(4.0 * c.g_star / c.e_star);
  return c;
}

/// Effective radius and mass of a contact; a wall or a frozen partner counts as infinite
/// (pass 0 for its radius or mass).
inline double effective(double a, double b) {
  if (a <= 0.0) return b;
  if (b <= 0.0) return a;
  return a * b / (a + b);
}

/// One contact's kinematics.
struct ContactState {
  double overlap = 0.0;  ///< delta > 0
  double r_star = 0.0;   ///< effective radius
  double m_star = 0.0;   ///< effective mass
  double v_n = 0.0;      ///< normal relative velocity (< 0 approaching)
  Vec3 v_t;              ///< tangential relative velocity at the contact point
};

struct ContactForce {
  double f_n = 0.0;  ///< normal force on i along n (> 0 repulsive)
  Vec3 f_t;          ///< tangential force on i
  double kt = 0.0;   ///< the tangential spring's stiffness this step (0 without one)
  bool sliding = false;
};

/// One species pair's constants in the form the law uses (contact_law.hpp): the settings
/// folded in, so that the law multiplies where it would otherwise branch. Both the scalar
/// contact_force() and the batch kernel read these same numbers.
struct LawConstants {
  double two_e_star = 0.0;               ///< 2 E*: Hertz S_n = 2 E* a
  double four_thirds_e_star = 0.0;       ///< (4/3) E*: Hertz f_n = (4/3) E* a delta
  double eight_fifteenths_e_star = 0.0;  ///< (8/15) E*: Hertz energy
  /// D = gamma_n / sqrt(k_n m*), from the restitution (restitution_damping.hpp; 0 for hkk).
  double normal_damping = 0.0;
  double hkk_one_and_half_a = 0.0;  ///< 1.5 A (hkk)
  double kt_factor = 0.0;           ///< mindlin: k_t / a = 8 G*; linear: k_t / k_n = kt_over_kn
  /// gamma_t = tangential_damping sqrt(k_t m*): the normal law's D; 0 without tangential
  /// damping and for hkk.
  double tangential_damping = 0.0;
  /// sqrt(k_t / k_n) where it is a constant of the law (linear: sqrt(kt_over_kn); mindlin on
  /// Hertz: sqrt(4 G* / E*)), so that sqrt(k_t m*) = sqrt(k_n m*) times it.
  double sqrt_kt_over_kn = 0.0;
  double mu_s = 0.0, mu_k = 0.0;
};

/// The law constants of one material pair under settings `s` (the restitution's damping is
/// the one that gives e with or without attraction, as s.limit_damping says).
LawConstants law_constants(const ContactSettings& s, const ContactPairConstants& c);

/// The full contact force (the law of contact_law.hpp, one contact). `xi` is the tangential
/// history: on entry the value after the last step (any orientation), on exit the updated
/// one. dt is the time step.
ContactForce contact_force(const ContactSettings& s, const LawConstants& law,
                           const ContactState& k, const Vec3& n, Vec3& xi, double dt);
/// The elastic energy of a contact after contact_force(): the normal spring plus the
/// tangential one with that evaluation's k_t and (updated) xi.
double elastic_energy(const ContactSettings& s, const LawConstants& law, const ContactState& k,
                      double kt, const Vec3& xi);
/// The same with the law constants made from `c` on the spot (tests, one-off contacts).
ContactForce contact_force(const ContactSettings& s, const ContactPairConstants& c,
                           const ContactState& k, const Vec3& n, Vec3& xi, double dt);

/// One contact for the contact/force-network dump and the analyses. partner < 0 marks a
/// wall: partner = -1 - wall index.
struct ContactRecord {
  std::int64_t tag_i = 0;
  std::int64_t partner = 0;
  Vec3 point;      ///< contact point (midway through the overlap)
  Vec3 normal;     ///< n, from j (or the wall) to i
  double overlap = 0.0;
  double f_n = 0.0;
  Vec3 f_t;
  Vec3 v_t;              ///< the tangential relative velocity the law used (of i against j)
  bool sliding = false;  ///< the contact slid in that evaluation (|f_t| = mu_k f_n)
};

/// Rayleigh time of a sphere (shear-wave travel): pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
inline double rayleigh_time(double radius, double mass_density, const GranularMaterial& m) {
  return std::numbers::pi * radius * std::sqrt(mass_density / m.shear_modulus()) /
         (0.1631 * m.poisson + 0.8766);
}

/// Duration of an elastic Hertz impact at normal speed v: 2.87 (m*^2 / (R* E*^2 v))^(1/5).
inline double hertz_contact_time(double m_star, double r_star, double e_star, double speed) {
  return 2.87 * std::pow(m_star * m_star / (r_star * e_star * e_star * speed), 0.2);
}

/// Peak force of an elastic Hertz impact at normal speed v:
/// (4/3) E* sqrt(R*) delta_max^1.5, delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
inline double hertz_peak_force(double m_star, double r_star, double e_star, double speed) {
  const double delta_max =
      std::pow(15.0 * m_star * speed * speed / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  return (4.0 / 3.0) * e_star * std::sqrt(r_star) * std::pow(delta_max, 1.5);
}

/// Duration of a hooke (linear spring-dashpot) contact: pi / sqrt(k_n/m* (1 - zeta^2)).
inline double hooke_contact_time(double kn, double m_star, double zeta) {
  return std::numbers::pi / std::sqrt(kn / m_star * (1.0 - zeta * zeta));
}

}  // namespace mesopart
