// Contact laws of frictional elastic spheres (DEM), as pure functions: one contact's normal
// and tangential force from its overlap, relative velocity and tangential history. Shared by
// sphere-sphere contacts (GranularPair), sphere-wall contacts (Walls) and the single-contact
// verification tests, so every path uses one implementation of the physics.
//
// Conventions: n points from j to i (n = (x_i - x_j)/|x_i - x_j|; for a wall, the wall's
// normal into the domain), overlap delta = r_i + r_j - |x_i - x_j| > 0, v_n = (v_i - v_j).n
// (< 0 while approaching; d(delta)/dt = -v_n), v_t the tangential relative velocity of i
// against j at the contact point. The force on i is F = f_n n + f_t; on j it is -F.
//
// Normal laws (per contact, with effective radius R*, mass m*, modulus E*):
//   hooke: f_n = k_n delta - gamma_n v_n,  gamma_n = 2 zeta sqrt(k_n m*),
//          zeta = -ln e / sqrt(pi^2 + ln^2 e)  ->  restitution exp(-pi zeta / sqrt(1-zeta^2)) = e
//   hertz: f_n = (4/3) E* sqrt(R*) delta^(3/2) - gamma_n v_n,
//          gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 E* sqrt(R* delta),
//          beta = ln e / sqrt(ln^2 e + pi^2)  (Tsuji et al. 1992 / LIGGGHTS hertz: e nearly
//          independent of impact speed)
//   hkk:   f_n = (4/3) E* sqrt(R*) (delta^(3/2) + (3/2) A sqrt(delta) d(delta)/dt)
//          (Kuwabara & Kono 1987, Brilliantov et al. 1996: A is a dissipative time; the
//          restitution falls with impact speed as 1 - c (A ...) v^(1/5) + ...)
// With limit_damping the normal force is clamped at 0 (no attraction as the spheres part);
// by default it is not, as in LAMMPS, so the hooke restitution is exactly the formula above.
//
// Tangential (history xi: the tangential spring's elongation, rotated with the contact):
//   linear:  k_t = kt_over_kn k_n (hooke) or kt_over_kn times the current normal stiffness;
//   mindlin: k_t = 8 G* a, a = sqrt(R* delta) (Mindlin 1949, no-slip stiffness);
//   f_t = -k_t xi - gamma_t v_t; gamma_t from the same damping ratio as the normal law
//   (hooke: 2 zeta sqrt(k_t m*); hertz/mindlin: -2 sqrt(5/6) beta sqrt(S_t m*), S_t = 8 G* a;
//   hkk: none). Coulomb with separate static and kinetic friction: the contact sticks while
//   |f_t| <= mu_s f_n; above that it slides with |f_t| = mu_k f_n, and xi is truncated to what
//   that force implies, xi = -(f_t + gamma_t v_t) / k_t, so the spring never stores more
//   than friction can hold.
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
  bool limit_damping = false;  ///< clamp f_n >= 0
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
  bool sliding = false;
};

/// What normal_force() computed on the way that the tangential law reuses.
struct NormalTerms {
  double stiffness = 0.0;  ///< elastic d f_n / d delta (hooke k_n; Hertz S_n = 2 E* a)
  double root = 0.0;       ///< a = sqrt(R* delta), the contact radius (Hertz laws; 0 for hooke)
  double sqrt_k_m = 0.0;   ///< sqrt(stiffness m*), the damping scale (0 for hkk)
};

/// Normal force, and (when `terms` is given) the quantities the tangential law shares.
/// Always inlined: it sits in the innermost pair loop, and as a call it cost more than the
/// arithmetic (bench_granular BM_GranularCompute).
[[gnu::always_inline]] inline double normal_force(const ContactSettings& s,
                                                  const ContactPairConstants& c,
                                                  const ContactState& k,
                                                  NormalTerms* terms = nullptr) {
  const double delta = k.overlap;
  double f = 0.0, kn = 0.0, root = 0.0, sqrt_k_m = 0.0;
  switch (s.normal) {
    case NormalModel::hooke: {
      kn = s.kn;
      sqrt_k_m = std::sqrt(s.kn * k.m_star);
      const double gamma = 2.0 * c.zeta * sqrt_k_m;
      f = s.kn * delta - gamma * k.v_n;
      break;
    }
    case NormalModel::hertz: {
      root = std::sqrt(k.r_star * delta);
      kn = 2.0 * c.e_star * root;  // S_n = d f / d delta of (4/3) E* sqrt(R) delta^1.5
      sqrt_k_m = std::sqrt(kn * k.m_star);
      const double gamma = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * sqrt_k_m;
      f = (4.0 / 3.0) * c.e_star * root * delta - gamma * k.v_n;
      break;
    }
    case NormalModel::hkk: {
      root = std::sqrt(k.r_star * delta);
      kn = 2.0 * c.e_star * root;
      // (4/3) E* sqrt(R*) (delta^1.5 + 1.5 A sqrt(delta) d delta/dt), d delta/dt = -v_n
      f = (4.0 / 3.0) * c.e_star * root * (delta - 1.5 * c.hkk_a * k.v_n);
      break;
    }
  }
  if (s.limit_damping && f < 0.0) f = 0.0;
  if (terms) *terms = {kn, root, sqrt_k_m};
  return f;
}

/// The full contact force. `xi` is the tangential history: on entry the value after the last
/// step (any orientation), on exit the updated one. dt is the time step.
[[gnu::always_inline]] inline ContactForce contact_force(const ContactSettings& s,
                                                         const ContactPairConstants& c,
                                                         const ContactState& k, const Vec3& n,
                                                         Vec3& xi, double dt) {
  ContactForce out;
  NormalTerms nt;
  out.f_n = normal_force(s, c, k, &nt);
  const double kn = nt.stiffness;
  if (s.tangential == TangentialModel::none) {
    xi = {};
    return out;
  }
  // Rotate the history into the current tangent plane, keeping its length (the contact
  // turned; the spring did not stretch).
  const double len2 = norm2(xi);
  if (len2 > 0.0) {
    Vec3 projected = xi - n * dot(xi, n);
    const double p2 = norm2(projected);
    xi = p2 > 0.0 ? projected * std::sqrt(len2 / p2) : Vec3{};
  }
  xi += k.v_t * dt;

  // sqrt(k_t m*) = sqrt(k_n m*) sqrt(k_t / k_n): the ratio is a constant of the law (mindlin
  // on Hertz: 8 G* a / (2 E* a) = 4 G*/E*), so the damping costs no square root of its own.
  double kt = 0.0, gamma_t = 0.0;
  if (s.tangential == TangentialModel::mindlin) {
    const double a = s.normal == NormalModel::hooke ? std::sqrt(k.r_star * k.overlap) : nt.root;
    kt = 8.0 * c.g_star * a;
    if (s.tangential_damping && s.normal != NormalModel::hkk) {
      const double sqrt_kt_m = s.normal == NormalModel::hooke
                                   ? std::sqrt(kt * k.m_star)
                                   : nt.sqrt_k_m * c.sqrt_mindlin_kt_over_hertz_kn;
      gamma_t = s.normal == NormalModel::hooke ? 2.0 * c.zeta * sqrt_kt_m
                                               : -2.0 * std::sqrt(5.0 / 6.0) * c.beta * sqrt_kt_m;
    }
  } else {  // linear
    kt = s.kt_over_kn * kn;
    if (s.tangential_damping && s.normal != NormalModel::hkk) {
      const double sqrt_kt_m = nt.sqrt_k_m * std::sqrt(s.kt_over_kn);
      gamma_t = s.normal == NormalModel::hooke ? 2.0 * c.zeta * sqrt_kt_m
                                               : -2.0 * std::sqrt(5.0 / 6.0) * c.beta * sqrt_kt_m;
    }
  }
  Vec3 ft = xi * (-kt) - k.v_t * gamma_t;
  const double ft_norm = norm(ft);
  const double fn_pos = std::max(out.f_n, 0.0);
  if (ft_norm > c.mu_s * fn_pos) {
    // Sliding: kinetic friction along the trial direction; truncate the spring to match.
    out.sliding = true;
    ft = ft_norm > 0.0 ? ft * (c.mu_k * fn_pos / ft_norm) : Vec3{};
    xi = kt > 0.0 ? (ft + k.v_t * gamma_t) * (-1.0 / kt) : Vec3{};
  }
  out.f_t = ft;
  return out;
}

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
