// The Chung & Ooi (2011) single-contact benchmark suite (Granular Matter 13, 643-656), the
// suite Yade, Kratos, MercuryDPM and pysph publish results for, through the whole engine
// (Simulation, GranularPair / Walls, NveSphere) with the library's default contact settings
// (Hertz + Mindlin). SI units as in the paper. Set-ups and references: chung_ooi.hpp; the
// derivations and the sweeps with plots: docs/validation.md ("Chung & Ooi (2011) suite") and
// validation/chung_ooi/run.sh.
//
// Every impact also audits the friction force step by step (chung_ooi.hpp, FrictionAudit):
// it never exceeds mu f_n, and whenever the contact slides it equals mu f_n and never points
// along the slip (f_t . v_t <= 0).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "chung_ooi.hpp"

using namespace mesopart;
using namespace mesopart::chung_ooi;

namespace {

constexpr double kPi = std::numbers::pi;

/// The step-by-step friction audit of one impact: never above mu f_n; sliding, exactly
/// mu f_n; along the contact points' slip v_t only while f_n falls (the tangential spring
/// releasing, FrictionAudit), and never so when the rigid-body contact slides throughout
/// (`gross`).
void expect_coulomb(const ImpactResult& r, bool gross, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_GT(r.contact_steps, 100u);
  EXPECT_LE(r.worst_excess, 1e-9);
  if (r.sliding_steps > 0) {
    EXPECT_LE(r.worst_coulomb, 1e-9);
  }
  EXPECT_EQ(r.along_slip_not_unloading, 0u);
  if (gross) {
    EXPECT_GE(r.sliding_steps + 2, r.loaded_steps);  // all but the first step or two
    EXPECT_LE(r.worst_alignment, 0.0);
  }
  fmt::print("  audit: {} contact steps, {} with f_n > 0, {} sliding, {} of them with f_t along "
             "v_t (unloading)\n",
             r.contact_steps, r.loaded_steps, r.sliding_steps, r.along_slip_steps);
}

/// Tangential and normal impulse of sphere 0.
struct Impulses {
  double jn, jt;
};
Impulses impulses(const ImpactSpec& spec, const ImpactResult& r) {
  const Vec3 n = contact_normal(spec);
  const double jn = dot(r.impulse, n);
  return {jn, norm(r.impulse - n * jn)};
}

}  // namespace

// Test 1: elastic normal impact of two identical spheres (R = 10 mm, 10 m/s each way; glass
// and limestone). Hertz: peak overlap, peak force and duration (chung_ooi.hpp,
// hertz_impact); the spheres part at the speed they met.
TEST(ChungOoi, Test1TwoSpheresElasticNormalImpactIsHertz) {
  for (const Solid& s : {glass, limestone}) {
    ImpactSpec spec = two_spheres(s, 0.01, 0.01, 10.0, 10.0, 0, 0, 1.0, 0.0);
    spec.steps_per_contact = 2000;
    const ImpactResult r = run_impact(spec);
    const HertzImpact h = hertz_impact(effective_mass(spec), effective_radius(spec),
                                       pair_constants(spec).e_star, 20.0);
    fmt::print("test 1 {}: delta_max {:.5g} m (Hertz {:.5g}), F_max {:.5g} N ({:.5g}), t_c "
               "{:.5g} s ({:.5g}), v' {:.7f} m/s\n",
               s.name, r.max_overlap, h.max_overlap, r.max_force, h.max_force, r.duration,
               h.duration, -r.v[0].x);
    EXPECT_NEAR(r.max_overlap, h.max_overlap, 1e-3 * h.max_overlap);
    EXPECT_NEAR(r.max_force, h.max_force, 2e-3 * h.max_force);
    EXPECT_NEAR(r.duration, h.duration, 2e-3 * h.duration);
    EXPECT_NEAR(-r.v[0].x, 10.0, 1e-4 * 10.0);
    EXPECT_NEAR(r.v[1].x, 10.0, 1e-4 * 10.0);
  }
}

// Test 2: elastic normal impact of a sphere on a rigid plane (R = 0.1 m, 0.2 m/s; Al alloy
// and Mg alloy).
TEST(ChungOoi, Test2SphereOnPlaneElasticNormalImpactIsHertz) {
  for (const Solid& s : {al_alloy, mg_alloy}) {
    ImpactSpec spec = sphere_on_plane(s, 0.1, 0.2, 0, 0, 1.0, 0.0);
    spec.steps_per_contact = 2000;
    const ImpactResult r = run_impact(spec);
    const HertzImpact h = hertz_impact(effective_mass(spec), effective_radius(spec),
                                       pair_constants(spec).e_star, 0.2);
    fmt::print("test 2 {}: delta_max {:.5g} m (Hertz {:.5g}), F_max {:.5g} N ({:.5g}), t_c "
               "{:.5g} s ({:.5g}), v' {:.7f} m/s\n",
               s.name, r.max_overlap, h.max_overlap, r.max_force, h.max_force, r.duration,
               h.duration, r.v[0].z);
    EXPECT_NEAR(r.max_overlap, h.max_overlap, 1e-3 * h.max_overlap);
    EXPECT_NEAR(r.max_force, h.max_force, 2e-3 * h.max_force);
    EXPECT_NEAR(r.duration, h.duration, 2e-3 * h.duration);
    EXPECT_NEAR(r.v[0].z, 0.2, 1e-4 * 0.2);
  }
}

// Test 3: normal impacts on the plane with restitution 0.2-1.0 (R = 2.5 mm, 3.9 m/s; Al
// oxide and cast iron): the rebound speed is e times the impact speed, for dry contacts (the
// default: the normal force never pulls) and for damping that may pull at the end.
TEST(ChungOoi, Test3RestitutionIsReproduced) {
  for (const bool dry : {true, false})
    for (const Solid& s : {al_oxide, cast_iron})
      for (const double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
        ImpactSpec spec = sphere_on_plane(s, 0.0025, 3.9, 0, 0, e, 0.0);
        spec.settings.limit_damping = dry;
        const ImpactResult r = run_impact(spec);
        const double measured = r.v[0].z / 3.9;
        fmt::print("test 3 {} e = {}{}: measured {:.5f}\n", s.name, e, dry ? "" : " (attracting)",
                   measured);
        EXPECT_NEAR(measured, e, 2e-3 * e) << s.name << (dry ? "" : " attracting");
      }
}

// Test 4: oblique impacts on the plane at 3.9 m/s from 5 to 85 degrees (Al oxide, R = 2.5 mm,
// e = 0.98, mu = 0.092). Rigid-body theory: the contact slides throughout above
// tan(theta) = 3.5 mu (1 + e) = 0.638 (32.5 deg), and then e_t = 1 - mu (1 + e) / tan(theta),
// omega' = -2.5 mu (1 + e) v_n / R; below that the sphere leaves rolling (e_t = 5/7). With
// Mindlin's compliance the contact slides throughout already from tan(theta) = 0.568 (29.6
// deg; chung_ooi.hpp): at 31 degrees rigid theory gives J_t = 0.943 mu J_n, the engine mu J_n.
TEST(ChungOoi, Test4ObliqueImpactAtConstantSpeed) {
  auto make = [](double deg) {
    const double a = deg * kPi / 180.0;
    return sphere_on_plane(al_oxide, 0.0025, 3.9 * std::cos(a), 3.9 * std::sin(a), 0, 0.98,
                           0.092);
  };
  for (const double deg : {5.0, 31.0, 45.0, 65.0, 85.0}) {
    const ImpactSpec spec = make(deg);
    const ImpactResult r = run_impact(spec);
    const RigidImpact rb = rigid_impact(spec);
    const Impulses j = impulses(spec, r);
    const double vt = spec.spheres[0].v.x;
    fmt::print("test 4 {:2.0f} deg: e_t {:.5f} (rigid {:.5f}), omega {:.5g} rad/s ({:.5g}), "
               "J_t/(mu J_n) {:.5f}, e_n {:.5f}\n",
               deg, r.v[0].x / vt, rb.v[0].x / vt, r.omega[0].y, rb.omega[0].y,
               j.jt / (spec.mu * j.jn), r.v[0].z / -spec.spheres[0].v.z);
    expect_coulomb(r, deg >= 45.0, fmt::format("test 4 at {} deg", deg));
    if (deg >= 45.0) {
      ASSERT_TRUE(rb.sliding);
      EXPECT_NEAR(j.jt / j.jn, spec.mu, 1e-3 * spec.mu);
      EXPECT_NEAR(r.v[0].x / vt, rb.v[0].x / vt, 1e-3);
      // The lever arm is R - delta/2 (delta_max/R = 0.6% here): 0.3% less spin than rigid.
      EXPECT_NEAR(r.omega[0].y, rb.omega[0].y, 5e-3 * std::abs(rb.omega[0].y));
    } else if (deg == 31.0) {
      ASSERT_FALSE(rb.sliding);
      EXPECT_NEAR(j.jt / (spec.mu * j.jn), 1.0, 1e-3);  // the Mindlin shift
    } else {
      // Sticking: below mu J_n, and the rebound is not the rigid rolling one (the tangential
      // spring gives some of its energy back: Maw et al. 1976).
      EXPECT_LT(j.jt / j.jn, 0.9 * spec.mu);
    }
  }
  const ImpactSpec ref = make(45);
  const double vn = approach_speed(ref);
  // Within 0.1% of mu J_n: the last steps of a damped dry contact stick (f_n falls to 0 at a
  // finite overlap), with an impulse below 1e-3 mu J_n up to near the rigid threshold.
  const double onset = std::tan(sliding_onset(make, 10.0, 45.0, 14, 1e-3) * kPi / 180.0);
  fmt::print("test 4: sliding throughout from tan(theta) = {:.4f} (rigid {:.4f}, Mindlin "
             "estimate {:.4f})\n",
             onset, rigid_sliding_threshold(ref) / vn, mindlin_sliding_threshold(ref) / vn);
  EXPECT_NEAR(onset, mindlin_sliding_threshold(ref) / vn, 0.02 * onset);
  EXPECT_LT(onset, 0.95 * rigid_sliding_threshold(ref) / vn);
}

// Test 5: oblique impacts at constant normal velocity 5 m/s and tangential velocity
// psi mu v_n (steel and polyethylene, R = 10 um, e = 1, mu = 0.3). Rigid theory: the
// contact point's slip after the impact is u' = v_t - 7 mu v_n above psi = 7, 0 below; the
// spin R omega' = -5 mu v_n above.
TEST(ChungOoi, Test5ObliqueImpactAtConstantNormalVelocity) {
  for (const Solid& s : {steel, polyethylene}) {
    auto make = [&](double psi) { return sphere_on_plane(s, 1e-5, 5.0, psi * 1.5, 0, 1.0, 0.3); };
    for (const double psi : {2.0, 9.0, 14.0}) {
      const ImpactSpec spec = make(psi);
      const ImpactResult r = run_impact(spec);
      const RigidImpact rb = rigid_impact(spec);
      const Impulses j = impulses(spec, r);
      const double slip = r.v[0].x - 1e-5 * r.omega[0].y, slip_rb = rb.v[0].x - 1e-5 * rb.omega[0].y;
      fmt::print("test 5 {} psi = {}: u'/(mu v_n) {:.5f} (rigid {:.5f}), R omega'/(mu v_n) "
                 "{:.5f} ({:.5f}), J_t/(mu J_n) {:.5f}\n",
                 s.name, psi, slip / 1.5, slip_rb / 1.5, 1e-5 * r.omega[0].y / 1.5,
                 1e-5 * rb.omega[0].y / 1.5, j.jt / (0.3 * j.jn));
      expect_coulomb(r, psi > 7, fmt::format("test 5 {} psi {}", s.name, psi));
      if (psi > 7) {
        EXPECT_NEAR(j.jt / j.jn, 0.3, 1e-4 * 0.3);
        // v_t' = v_t - mu (1 + e) v_n exactly (J_t = mu J_n); the spin is smaller by the
        // lever arm R - delta/2 (delta_max / R = 0.4% for steel, 4% for polyethylene here).
        EXPECT_NEAR(r.v[0].x, rb.v[0].x, 1e-4 * 1.5);
        const double arm = 0.5 * r.max_overlap / 1e-5;
        EXPECT_NEAR(r.omega[0].y, rb.omega[0].y, (arm + 1e-3) * std::abs(rb.omega[0].y));
        EXPECT_LT(std::abs(r.omega[0].y), std::abs(rb.omega[0].y));
      } else {
        EXPECT_LT(j.jt / j.jn, 0.9 * 0.3);
      }
    }
    const ImpactSpec ref = make(1.0);
    const double onset = sliding_onset(make, 2.0, 9.0, 14);  // to 1e-6: e = 1, no damping
    fmt::print("test 5 {}: sliding throughout from psi = {:.4f} (rigid {:.4f}, Mindlin "
               "estimate {:.4f})\n",
               s.name, onset, rigid_sliding_threshold(ref) / 1.5, mindlin_sliding_threshold(ref) / 1.5);
    EXPECT_NEAR(onset, mindlin_sliding_threshold(ref) / 1.5, 0.02 * onset);
  }
}

// Test 6: a sphere spinning at omega_0 about a horizontal axis hits the plane normally (Al
// alloy and nylon, R = 0.1 m, v_n = 0.2 m/s, e = 0.5, mu = 0.4). Its contact point slips at
// R omega_0; rigid theory: it slides throughout above omega_0 = 3.5 mu (1 + e) v_n / R =
// 4.2 rad/s and leaves at v_t' = mu (1 + e) v_n = 0.12 m/s with omega' = omega_0 - 3 rad/s;
// below, it leaves rolling at v_t' = (2/7) R omega_0. The check: at 21 rad/s,
// J_t = mu J_n and v_t' = 0.12 m/s within 0.5%.
TEST(ChungOoi, Test6SpinningSphereOnPlane) {
  for (const Solid& s : {al_alloy, nylon}) {
    for (const double w : {1.0, 10.0, 21.0}) {
      const ImpactSpec spec = sphere_on_plane(s, 0.1, 0.2, 0, w, 0.5, 0.4);
      const ImpactResult r = run_impact(spec);
      const RigidImpact rb = rigid_impact(spec);
      const Impulses j = impulses(spec, r);
      fmt::print("test 6 {} omega0 = {}: v_t' {:.6f} m/s (rigid {:.6f}), omega' {:.5f} ({:.5f}), "
                 "J_t/(mu J_n) {:.5f}, e {:.5f}\n",
                 s.name, w, r.v[0].x, rb.v[0].x, r.omega[0].y, rb.omega[0].y,
                 j.jt / (0.4 * j.jn), r.v[0].z / 0.2);
      expect_coulomb(r, w > 4.2, fmt::format("test 6 {} omega0 {}", s.name, w));
      if (w > 4.2) {
        EXPECT_NEAR(j.jt / j.jn, 0.4, 5e-3 * 0.4);
        EXPECT_NEAR(r.v[0].x, 0.12, 5e-3 * 0.12);
        EXPECT_NEAR(r.omega[0].y, w - 3.0, 5e-3 * 3.0);
      } else {
        EXPECT_LT(j.jt / j.jn, 0.9 * 0.4);
      }
    }
    auto make = [&](double w) { return sphere_on_plane(s, 0.1, 0.2, 0, w, 0.5, 0.4); };
    const double onset = sliding_onset(make, 1.0, 10.0, 14);
    fmt::print("test 6 {}: sliding throughout from omega0 = {:.4f} rad/s (rigid {:.4f}, "
               "Mindlin estimate {:.4f})\n",
               s.name, onset, rigid_sliding_threshold(make(1)) / 0.1,
               mindlin_sliding_threshold(make(1)) / 0.1);
    // The elastic estimate bounds the shift; with the damping of e = 0.5 the dry contact's
    // last steps stick and the strict onset stays near the rigid threshold.
    EXPECT_GT(onset, mindlin_sliding_threshold(make(1)) / 0.1);
    EXPECT_LT(onset, rigid_sliding_threshold(make(1)) / 0.1);
  }
}

// Test 7: two identical spheres (Al alloy and copper, R = 0.1 m, 0.2 m/s each way, e = 0.5,
// mu = 0.4) with spins about the same axis. Parallel spins (equal omega): the contact slips
// at 2 R omega, sliding throughout above 3.5 mu (1 + e) v_rel / (2R) = 4.2 rad/s; each
// sphere then leaves with v_t' = mu (1 + e) v_rel / 2 = 0.12 m/s (opposite ways) and
// omega' = omega - 3 rad/s. Antiparallel spins (omega, -omega): the contact points move
// together, there is no friction, and velocities and spins are unchanged.
TEST(ChungOoi, Test7TwoSpinningSpheres) {
  for (const Solid& s : {al_alloy, copper}) {
    const double w = 10.0;
    const ImpactSpec par = two_spheres(s, 0.1, 0.1, 0.2, 0.2, w, w, 0.5, 0.4);
    const ImpactResult r = run_impact(par);
    const RigidImpact rb = rigid_impact(par);
    const Impulses j = impulses(par, r);
    fmt::print("test 7 {} parallel {} rad/s: v_y' {:.6f} / {:.6f} m/s (rigid {:.6f}), omega' "
               "{:.5f} / {:.5f} ({:.5f}), J_t/(mu J_n) {:.5f}\n",
               s.name, w, r.v[0].y, r.v[1].y, rb.v[0].y, r.omega[0].z, r.omega[1].z,
               rb.omega[0].z, j.jt / (0.4 * j.jn));
    expect_coulomb(r, true, fmt::format("test 7 {} parallel", s.name));
    ASSERT_TRUE(rb.sliding);
    EXPECT_NEAR(j.jt / j.jn, 0.4, 5e-3 * 0.4);
    EXPECT_NEAR(r.v[0].y, -0.12, 5e-3 * 0.12);
    EXPECT_NEAR(r.v[1].y, 0.12, 5e-3 * 0.12);
    EXPECT_NEAR(r.omega[0].z, w - 3.0, 5e-3 * 3.0);
    EXPECT_NEAR(r.omega[1].z, w - 3.0, 5e-3 * 3.0);

    const ImpactSpec anti = two_spheres(s, 0.1, 0.1, 0.2, 0.2, w, -w, 0.5, 0.4);
    const ImpactResult ra = run_impact(anti);
    fmt::print("test 7 {} antiparallel: v_y' {:.3g}, omega' {:.9f} / {:.9f}, e {:.5f}\n", s.name,
               ra.v[0].y, ra.omega[0].z, ra.omega[1].z, -ra.v[0].x / 0.2);
    EXPECT_LT(std::abs(ra.v[0].y), 1e-12);
    EXPECT_NEAR(ra.omega[0].z, w, 1e-12 * w);
    EXPECT_NEAR(ra.omega[1].z, -w, 1e-12 * w);
    EXPECT_NEAR(-ra.v[0].x / 0.2, 0.5, 0.01 * 0.5);
  }
}

// Test 8: a sphere (R = 0.1 m, 0.2 m/s, spinning at omega_0) hits a resting sphere five times
// larger (125 times heavier, same material; Al alloy and nylon; e = 0.5, mu = 0.4). The slip
// R omega_0 slides throughout above 3.5 mu (1 + e) v_n / R = 4.2 rad/s, the tangential
// impulse mu (1 + e) m* v_n shared by the two spheres as their masses and inertias say
// (chung_ooi.hpp, rigid_impact); below, both leave with their contact points moving together.
TEST(ChungOoi, Test8SpheresOfDifferentSizes) {
  for (const Solid& s : {al_alloy, nylon})
    for (const double w : {2.0, 15.0}) {
      const ImpactSpec spec = two_spheres(s, 0.1, 0.5, 0.2, 0.0, w, 0.0, 0.5, 0.4);
      const ImpactResult r = run_impact(spec);
      const RigidImpact rb = rigid_impact(spec);
      const Impulses j = impulses(spec, r);
      fmt::print("test 8 {} omega0 = {}: v0_y' {:.6f} (rigid {:.6f}), omega0' {:.5f} ({:.5f}), "
                 "v1_y' {:.3e} ({:.3e}), omega1' {:.4e} ({:.4e}), J_t/(mu J_n) {:.5f}\n",
                 s.name, w, r.v[0].y, rb.v[0].y, r.omega[0].z, rb.omega[0].z, r.v[1].y,
                 rb.v[1].y, r.omega[1].z, rb.omega[1].z, j.jt / (0.4 * j.jn));
      expect_coulomb(r, rb.sliding, fmt::format("test 8 {} omega0 {}", s.name, w));
      // Momentum and angular momentum about the contact point are exchanged exactly.
      const double m0 = spec.spheres[0].mass(), m1 = spec.spheres[1].mass();
      EXPECT_NEAR(m0 * r.v[0].y + m1 * r.v[1].y, 0.0, 1e-12 * m0);
      if (rb.sliding) {
        EXPECT_NEAR(j.jt / j.jn, 0.4, 5e-3 * 0.4);
        EXPECT_NEAR(r.v[0].y, rb.v[0].y, 5e-3 * std::abs(rb.v[0].y));
        EXPECT_NEAR(r.omega[0].z, rb.omega[0].z, 5e-3 * std::abs(rb.omega[0].z - w));
        EXPECT_NEAR(r.omega[1].z, rb.omega[1].z, 5e-3 * std::abs(rb.omega[1].z));
      } else {
        EXPECT_LT(j.jt / j.jn, 0.9 * 0.4);
      }
    }
}
