#include "mesopart/interactions/granular/contact_model.hpp"

#include <fmt/format.h>

#include "mesopart/interactions/granular/contact_law.hpp"
#include "mesopart/interactions/granular/restitution_damping.hpp"

namespace mesopart {

void GranularMaterial::validate(const std::string& where) const {
  auto fail = [&](const std::string& key, const std::string& what, const std::string& hint) {
    throw Error(fmt::format("{} = {}", key, what), where + "." + key, hint);
  };
  if (!(young > 0) || !std::isfinite(young))
    fail("young", fmt::format("{} must be > 0 and finite", young),
         "Young's modulus in force per area of your units (e.g. 3e9 for 3 GPa in SI)");
  if (!(poisson > -1.0 && poisson < 0.5))
    fail("poisson", fmt::format("{} is outside (-1, 0.5)", poisson),
         "the Poisson ratio of a stable isotropic solid lies in (-1, 0.5); 0.3 is typical");
  if (!(restitution > 0.0 && restitution <= 1.0))
    fail("restitution", fmt::format("{} is outside (0, 1]", restitution),
         "1 is elastic; e -> 0 would need infinite damping");
  if (!(mu_s >= 0) || !std::isfinite(mu_s))
    fail("mu_s", fmt::format("{} must be >= 0", mu_s), "static friction coefficient");
  if (!(mu_k >= 0) || !std::isfinite(mu_k))
    fail("mu_k", fmt::format("{} must be >= 0", mu_k), "kinetic friction coefficient");
  if (mu_k > mu_s)
    fail("mu_k", fmt::format("{} is larger than mu_s = {}", mu_k, mu_s),
         "kinetic friction cannot exceed static friction: set mu_k <= mu_s");
  if (!(hkk_a >= 0) || !std::isfinite(hkk_a))
    fail("hkk_a", fmt::format("{} must be >= 0", hkk_a),
         "the Kuwabara-Kono dissipative time A (0: elastic)");
}

namespace {

// contact_law.hpp's math policy for one contact in doubles.
struct ScalarMath {
  using Num = double;
  using Vec = Vec3;
  using Mask = bool;
  static double splat(double a) { return a; }
  static double sqrt(double a) { return std::sqrt(a); }
  static double select(bool m, double a, double b) { return m ? a : b; }
  static Vec3 select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
};

template <NormalModel kNormal, TangentialModel kTangential>
ContactForce contact_force_of(const ContactSettings& s, const LawConstants& constants,
                              const ContactState& k, const Vec3& n, Vec3& xi, double dt) {
  const auto law = [&constants](double LawConstants::*member) { return constants.*member; };
  const contact_law::Normal<ScalarMath> nt = contact_law::normal<ScalarMath, kNormal>(
      law, s.kn, s.limit_damping, k.overlap, k.r_star, k.m_star, k.v_n);
  const contact_law::Tangential<ScalarMath> tt =
      contact_law::tangential<ScalarMath, kNormal, kTangential>(law, nt, k.overlap, k.r_star,
                                                                 k.m_star, n, k.v_t, xi, dt);
  ContactForce out;
  out.f_n = nt.f_n;
  out.f_t = tt.f_t;
  out.kt = tt.kt;
  out.sliding = tt.sliding;
  return out;
}

template <NormalModel kNormal, TangentialModel kTangential>
double elastic_energy_of(const ContactSettings& s, const LawConstants& constants,
                         const ContactState& k, double kt, const Vec3& xi) {
  const auto law = [&constants](double LawConstants::*member) { return constants.*member; };
  const double root = kNormal == NormalModel::hooke ? 0.0 : std::sqrt(k.r_star * k.overlap);
  return contact_law::elastic_energy<ScalarMath, kNormal, kTangential>(law, s.kn, k.overlap, root,
                                                                        kt, xi);
}

template <NormalModel kNormal>
double elastic_energy_normal(const ContactSettings& s, const LawConstants& law,
                             const ContactState& k, double kt, const Vec3& xi) {
  switch (s.tangential) {
    case TangentialModel::none:
      return elastic_energy_of<kNormal, TangentialModel::none>(s, law, k, kt, xi);
    case TangentialModel::linear:
      return elastic_energy_of<kNormal, TangentialModel::linear>(s, law, k, kt, xi);
    case TangentialModel::mindlin:
      return elastic_energy_of<kNormal, TangentialModel::mindlin>(s, law, k, kt, xi);
  }
  return 0.0;
}

template <NormalModel kNormal>
ContactForce contact_force_normal(const ContactSettings& s, const LawConstants& law,
                                  const ContactState& k, const Vec3& n, Vec3& xi, double dt) {
  switch (s.tangential) {
    case TangentialModel::none:
      return contact_force_of<kNormal, TangentialModel::none>(s, law, k, n, xi, dt);
    case TangentialModel::linear:
      return contact_force_of<kNormal, TangentialModel::linear>(s, law, k, n, xi, dt);
    case TangentialModel::mindlin:
      return contact_force_of<kNormal, TangentialModel::mindlin>(s, law, k, n, xi, dt);
  }
  return {};
}

}  // namespace

LawConstants law_constants(const ContactSettings& s, const ContactPairConstants& c) {
  LawConstants k;
  k.two_e_star = 2.0 * c.e_star;
  k.four_thirds_e_star = (4.0 / 3.0) * c.e_star;
  k.eight_fifteenths_e_star = (8.0 / 15.0) * c.e_star;
  const double damping =
      s.normal == NormalModel::hkk
          ? 0.0
          : normal_damping_for_restitution(s.normal, c.restitution, s.limit_damping);
  k.normal_damping = damping;
  k.hkk_one_and_half_a = 1.5 * c.hkk_a;
  k.kt_factor = s.tangential == TangentialModel::mindlin ? 8.0 * c.g_star : s.kt_over_kn;
  if (s.tangential_damping && s.normal != NormalModel::hkk) k.tangential_damping = damping;
  k.sqrt_kt_over_kn = s.tangential == TangentialModel::linear ? std::sqrt(s.kt_over_kn)
                                                              : c.sqrt_mindlin_kt_over_hertz_kn;
  k.mu_s = c.mu_s;
  k.mu_k = c.mu_k;
  return k;
}

ContactForce contact_force(const ContactSettings& s, const LawConstants& law,
                           const ContactState& k, const Vec3& n, Vec3& xi, double dt) {
  switch (s.normal) {
    case NormalModel::hooke:
      return contact_force_normal<NormalModel::hooke>(s, law, k, n, xi, dt);
    case NormalModel::hertz:
      return contact_force_normal<NormalModel::hertz>(s, law, k, n, xi, dt);
    case NormalModel::hkk:
      return contact_force_normal<NormalModel::hkk>(s, law, k, n, xi, dt);
  }
  return {};
}

double elastic_energy(const ContactSettings& s, const LawConstants& law, const ContactState& k,
                      double kt, const Vec3& xi) {
  switch (s.normal) {
    case NormalModel::hooke: return elastic_energy_normal<NormalModel::hooke>(s, law, k, kt, xi);
    case NormalModel::hertz: return elastic_energy_normal<NormalModel::hertz>(s, law, k, kt, xi);
    case NormalModel::hkk: return elastic_energy_normal<NormalModel::hkk>(s, law, k, kt, xi);
  }
  return 0.0;
}

ContactForce contact_force(const ContactSettings& s, const ContactPairConstants& c,
                           const ContactState& k, const Vec3& n, Vec3& xi, double dt) {
  return contact_force(s, law_constants(s, c), k, n, xi, dt);
}

}  // namespace mesopart
