// The contact law's Coulomb rule and its damping calibration (contact_law.hpp,
// restitution_damping.hpp): in gross sliding friction is exactly mu_k f_n against the slip at
// every step whatever the damping, the spring then stores the friction force alone, the
// default normal force never pulls, and the damping gives the restitution that was set with
// and without attraction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/granular/restitution_damping.hpp"

using namespace mesopart;

namespace {

GranularMaterial material(double e, double mu) {
  GranularMaterial m;
  m.young = 7e10;
  m.poisson = 0.33;
  m.restitution = e;
  m.mu_s = mu;
  m.mu_k = mu;
  return m;
}

}  // namespace

TEST(ContactLaw, NormalForceNeverPullsByDefault) {
  const ContactSettings s;
  EXPECT_TRUE(s.limit_damping);
  const ContactPairConstants c = combine_materials(material(0.3, 0.4), material(0.3, 0.4));
  ContactState k;
  k.overlap = 1e-9;  // nearly apart, parting fast: the dashpot outweighs the spring
  k.r_star = 0.1;
  k.m_star = 1.0;
  k.v_n = 1.0;
  Vec3 xi;
  EXPECT_EQ(contact_force(s, c, k, {0, 0, 1}, xi, 1e-6).f_n, 0.0);
  ContactSettings pulling = s;
  pulling.limit_damping = false;
  xi = {};
  EXPECT_LT(contact_force(pulling, c, k, {0, 0, 1}, xi, 1e-6).f_n, 0.0);
}

// A contact sliding at a speed where the tangential dashpot alone would exceed mu f_n, its
// overlap (so k_t ~ delta^1/2 and gamma_t ~ delta^1/4) growing then shrinking as in an impact:
// at every step friction is mu f_n and opposes the slip, and the spring holds -f_t / k_t.
// (The rule that stores -(f_t + gamma_t v_t) / k_t, LAMMPS's, fails this: its spring points
// against the slip and, as k_t outgrows gamma_t, pushes along it.)
TEST(ContactLaw, GrossSlidingIsCoulombAtEveryStep) {
  for (const TangentialModel tangential : {TangentialModel::mindlin, TangentialModel::linear}) {
    ContactSettings s;
    s.normal = NormalModel::hertz;
    s.tangential = tangential;
    const double mu = 0.4;
    const ContactPairConstants c = combine_materials(material(0.5, mu), material(0.5, mu));
    const LawConstants law = law_constants(s, c);
    const Vec3 n{0, 0, 1};
    const double dt = 1e-6, delta_max = 2e-5;
    Vec3 xi;
    int steps = 0;
    for (double t = 0; t < 1.0; t += 1e-3) {
      ContactState k;
      k.overlap = delta_max * std::sin(std::numbers::pi * (t + 5e-4));
      k.r_star = 0.1;
      k.m_star = 1.0;
      k.v_n = -0.2 * std::cos(std::numbers::pi * (t + 5e-4));
      k.v_t = {2.0, 0.0, 0.0};
      const ContactForce cf = contact_force(s, law, k, n, xi, dt);
      ASSERT_TRUE(cf.sliding) << "t = " << t;
      if (cf.f_n == 0.0) {  // parting fast, the dashpot cancels the spring: a dry contact is idle
        EXPECT_EQ(cf.f_t, Vec3{});
        EXPECT_EQ(xi, Vec3{});
        continue;
      }
      ++steps;
      EXPECT_NEAR(norm(cf.f_t), mu * cf.f_n, 1e-12 * cf.f_n) << "t = " << t;
      EXPECT_LT(dot(cf.f_t, k.v_t), 0.0) << "t = " << t;
      EXPECT_NEAR(norm(cf.f_t * (1.0 / norm(cf.f_t)) + Vec3{1, 0, 0}), 0.0, 1e-12);
      ASSERT_GT(cf.kt, 0.0);
      const Vec3 stored = cf.f_t * (-1.0 / cf.kt);
      EXPECT_NEAR(norm(xi - stored), 0.0, 1e-12 * norm(stored));
    }
    EXPECT_GT(steps, 600);
  }
}

// A sticking contact keeps the whole trial elongation and the force -k_t xi - gamma_t v_t.
TEST(ContactLaw, StickingKeepsTheTrialSpringAndTheDashpot) {
  ContactSettings s;
  const ContactPairConstants c = combine_materials(material(0.5, 0.4), material(0.5, 0.4));
  const LawConstants law = law_constants(s, c);
  ContactState k;
  k.overlap = 1e-5;
  k.r_star = 0.1;
  k.m_star = 1.0;
  k.v_n = 0.0;
  k.v_t = {1e-4, 0, 0};
  Vec3 xi{1e-9, 0, 0};
  const double dt = 1e-6;
  const ContactForce cf = contact_force(s, law, k, {0, 0, 1}, xi, dt);
  ASSERT_FALSE(cf.sliding);
  EXPECT_DOUBLE_EQ(xi.x, 1e-9 + 1e-4 * dt);
  const double gamma_t = law.tangential_damping *
                         std::sqrt(cf.kt * k.m_star);  // sqrt(k_t m*) up to the ratio's rounding
  EXPECT_NEAR(cf.f_t.x, -cf.kt * xi.x - gamma_t * k.v_t.x, 1e-9 * std::abs(cf.f_t.x));
  EXPECT_LT(norm(cf.f_t), 0.4 * cf.f_n);
}

// The damping is the closed form when the force may pull, the calibrated one when it may not,
// and either gives the restitution that was set.
TEST(ContactLaw, DampingGivesTheRestitutionThatWasSet) {
  for (const NormalModel normal : {NormalModel::hooke, NormalModel::hertz}) {
    for (const double e : {0.05, 0.2, 0.5, 0.8, 0.99}) {
      const double open = normal_damping_for_restitution(normal, e, false);
      const double dry = normal_damping_for_restitution(normal, e, true);
      EXPECT_NEAR(restitution_for_normal_damping(normal, open, false), e, 1e-6) << e;
      EXPECT_NEAR(restitution_for_normal_damping(normal, dry, true), e, 1e-9) << e;
      // Clamped, the closed-form damping would give too lively a bounce: more is needed.
      EXPECT_GT(restitution_for_normal_damping(normal, open, true), e + 1e-5) << e;
      EXPECT_GT(dry, open);
    }
    EXPECT_EQ(normal_damping_for_restitution(normal, 1.0, true), 0.0);
  }
  // The closed forms: hooke 2 zeta, hertz -2 sqrt(5/6) beta.
  const double log_e = std::log(0.5), pi2 = std::numbers::pi * std::numbers::pi;
  EXPECT_DOUBLE_EQ(normal_damping_for_restitution(NormalModel::hooke, 0.5, false),
                   2.0 * (-log_e / std::sqrt(pi2 + log_e * log_e)));
  EXPECT_DOUBLE_EQ(normal_damping_for_restitution(NormalModel::hertz, 0.5, false),
                   -2.0 * std::sqrt(5.0 / 6.0) * (log_e / std::sqrt(log_e * log_e + pi2)));
  // The size of the clamp's effect (Hertz, e = 0.5 set, closed-form damping; docs/input-reference.md):
  EXPECT_NEAR(restitution_for_normal_damping(
                  NormalModel::hertz, normal_damping_for_restitution(NormalModel::hertz, 0.5, false),
                  true),
              0.550, 0.002);
}
