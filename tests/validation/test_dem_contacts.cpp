// Single-contact verification of the DEM contact laws through the whole engine (Simulation,
// neighbour list, GranularPair, Walls, Gravity, NveSphere), in the spirit of the MFiX DEM-01..06
// verification suite (Garg, Galvin, Li & Pannala, 2012): free fall; the restitution of the
// linear spring-dashpot, exp(-pi zeta / sqrt(1 - zeta^2)); the duration and peak force of an
// elastic Hertz impact (Johnson, Contact Mechanics, 1985); the Kuwabara-Kono restitution
// falling with impact speed as 1 - C1 A alpha^(2/5) v^(1/5) (Schwager & Poeschel, PRE 57, 650
// (1998): C1 = 1.15344); a sliding sphere that ends up rolling at 5/7 of its speed; oblique
// impacts in the sliding and sticking regimes (Maw, Barber & Fawcett 1976; Thornton 1997);
// plus energy conservation of an elastic frictionless gas, momentum and angular momentum of a
// free frictional cluster, and an exact resume with contact history.
//
// Units are arbitrary and consistent (radius 0.5, density chosen for unit mass, E = 1e5): the
// laws are scale-free, and a contact lasts ~0.03 time units here.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "mesopart/integrators/nve_sphere.hpp"
#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/interactions/gravity.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;

namespace {

constexpr double kRadius = 0.5;
constexpr double kMass = 1.0;
constexpr double kYoung = 1.0e5;
constexpr double kPoisson = 0.3;

GranularMaterial material(double e, double mu = 0.0, double hkk_a = 0.0) {
  GranularMaterial m;
  m.young = kYoung;
  m.poisson = kPoisson;
  m.restitution = e;
  m.mu_s = mu;
  m.mu_k = mu;
  m.hkk_a = hkk_a;
  return m;
}

/// A bounded (or periodic) box with one species of unit-mass spheres.
System empty_system(double length, bool periodic) {
  System s;
  s.box = Box({0, 0, 0}, {length, length, length}, {periodic, periodic, periodic});
  s.species.add({"grain", kMass, kRadius});
  s.constrained_dof = 0;
  return s;
}

struct Rig {
  std::unique_ptr<Simulation> sim;
  GranularPair* pair = nullptr;
  Walls* walls = nullptr;
};

Rig make_rig(System s, const ContactSettings& settings, const GranularMaterial& grain,
             double dt, std::vector<WallSpec> walls = {}, Vec3 gravity = {}) {
  s.dt = dt;
  Rig rig;
  rig.sim = std::make_unique<Simulation>(std::move(s));
  auto pair = std::make_unique<GranularPair>(settings, std::vector<GranularMaterial>{grain},
                                             std::vector<bool>{false});
  rig.pair = pair.get();
  rig.sim->add_interaction(std::move(pair));
  if (!walls.empty()) {
    auto w = std::make_unique<Walls>(settings, std::vector<GranularMaterial>{grain},
                                     std::vector<bool>{false}, std::move(walls));
    rig.walls = w.get();
    rig.sim->add_interaction(std::move(w));
  }
  if (norm2(gravity) > 0) rig.sim->add_interaction(std::make_unique<Gravity>(gravity));
  rig.sim->set_integrator(std::make_unique<NveSphere>());
  rig.sim->neighbor_list().set_skin(0.2 * kRadius);
  rig.sim->setup();
  return rig;
}

ContactSettings settings(NormalModel normal, TangentialModel tangential, double kn = 0.0) {
  ContactSettings s;
  s.normal = normal;
  s.tangential = tangential;
  s.kn = kn;
  return s;
}

double e_star() { return 1.0 / (2.0 * (1.0 - kPoisson * kPoisson) / kYoung); }

/// Two spheres approaching head-on along x at relative speed `speed` (centre of mass at rest),
/// starting just apart. Returns the relative speed after they part, the contact duration and
/// the largest overlap; the run ends once they are 0.1 r apart again.
struct Impact {
  double rebound = 0, duration = 0, max_overlap = 0;
};

Impact head_on(const ContactSettings& cs, const GranularMaterial& m, double speed, double dt) {
  System s = empty_system(10.0, false);
  const double gap = 0.01 * kRadius;
  s.particles.add({5.0 - kRadius - gap / 2, 5, 5}, {speed / 2, 0, 0}, kMass, kRadius, 0, 1);
  s.particles.add({5.0 + kRadius + gap / 2, 5, 5}, {-speed / 2, 0, 0}, kMass, kRadius, 0, 2);
  Rig rig = make_rig(std::move(s), cs, m, dt);
  Impact out;
  bool touched = false;
  auto& p = rig.sim->system().particles;
  for (int step = 0; step < 10'000'000; ++step) {
    rig.sim->run(1, false);
    // Locals may have been re-sorted: find them by tag.
    const std::size_t a = p.tag[0] == 1 ? 0 : 1, b = 1 - a;
    const double overlap = 2 * kRadius - norm(p.x[b] - p.x[a]);
    if (overlap > 0) {
      touched = true;
      out.duration += dt;
      out.max_overlap = std::max(out.max_overlap, overlap);
    } else if (touched && -overlap > 0.1 * kRadius) {
      out.rebound = p.v[b].x - p.v[a].x;
      return out;
    }
  }
  ADD_FAILURE() << "the spheres never separated";
  return out;
}

}  // namespace

// DEM-01 in spirit: a sphere in free fall follows z0 - g t^2 / 2 (velocity Verlet is exact
// for a constant force, so to round-off).
TEST(DemContacts, FreeFall) {
  System s = empty_system(100.0, false);
  s.particles.add({50, 50, 90}, {}, kMass, kRadius, 0, 1);
  const double g = 9.81, dt = 1e-3;
  Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin),
                     material(0.5, 0.3), dt, {}, {0, 0, -g});
  rig.sim->run(2000, false);
  const double t = 2000 * dt;
  const auto& p = rig.sim->system().particles;
  EXPECT_NEAR(p.x[0].z, 90.0 - 0.5 * g * t * t, 1e-9);
  EXPECT_NEAR(p.v[0].z, -g * t, 1e-9);
}

// DEM-02: the linear spring-dashpot's restitution is e. Letting the damping pull
// (limit_damping = false, LAMMPS's default), it is exp(-pi zeta / sqrt(1 - zeta^2)) = e for the
// closed-form zeta and the contact lasts pi / sqrt(k/m* (1 - zeta^2)); a dry contact (the
// default) ends as soon as the force would pull, with the damping calibrated to the same e.
TEST(DemContacts, HookeRestitutionMatchesDampingRatio) {
  const double kn = 1.0e4;
  for (const bool dry : {false, true}) {
    for (const double e : {0.3, 0.7, 1.0}) {
      const ContactPairConstants c = combine_materials(material(e), material(e));
      const double tc = hooke_contact_time(kn, 0.5 * kMass, c.zeta);
      ContactSettings cs = settings(NormalModel::hooke, TangentialModel::none, kn);
      cs.limit_damping = dry;
      const Impact r = head_on(cs, material(e), 1.0, tc / 2000);
      fmt::print("hooke e = {}{}: rebound {:.5f}, contact {:.5g} (analytic, attracting {:.5g})\n",
                 e, dry ? " (dry)" : "", r.rebound, r.duration, tc);
      EXPECT_NEAR(r.rebound, e, 2e-3);
      if (!dry) {
        EXPECT_NEAR(r.duration, tc, 2e-3 * tc);
      }
    }
  }
}

// DEM-04 in spirit: an elastic Hertz impact lasts 2.87 (m*^2 / (R* E*^2 v))^(1/5) and peaks at
// (4/3) E* sqrt(R*) delta_max^(3/2); the spheres part at the speed they met.
TEST(DemContacts, HertzDurationAndPeakForce) {
  const double m_star = 0.5 * kMass, r_star = 0.5 * kRadius;
  for (const double v : {0.1, 1.0, 5.0}) {
    const double tc = hertz_contact_time(m_star, r_star, e_star(), v);
    const Impact r = head_on(settings(NormalModel::hertz, TangentialModel::none), material(1.0),
                             v, tc / 1000);
    const double peak = (4.0 / 3.0) * e_star() * std::sqrt(r_star) * std::pow(r.max_overlap, 1.5);
    const double peak_expected = hertz_peak_force(m_star, r_star, e_star(), v);
    fmt::print("hertz v = {}: duration {:.5g} (analytic {:.5g}), peak force {:.5g} ({:.5g}), "
               "rebound {:.6f}\n",
               v, r.duration, tc, peak, peak_expected, r.rebound / v);
    EXPECT_NEAR(r.duration, tc, 0.01 * tc);
    EXPECT_NEAR(peak, peak_expected, 0.01 * peak_expected);
    EXPECT_NEAR(r.rebound / v, 1.0, 1e-4);
  }
}

// The Hertz law's restitution is the e that was set, at any impact speed, whether the damping
// may pull (closed-form damping) or not (calibrated damping, the default).
TEST(DemContacts, HertzRestitutionIsAsSetWithAndWithoutAttraction) {
  const double m_star = 0.5 * kMass, r_star = 0.5 * kRadius;
  for (const bool dry : {false, true})
    for (const double e : {0.2, 0.8})
      for (const double v : {0.1, 3.0}) {
        const double tc = hertz_contact_time(m_star, r_star, e_star(), v);
        ContactSettings cs = settings(NormalModel::hertz, TangentialModel::none);
        cs.limit_damping = dry;
        const Impact r = head_on(cs, material(e), v, tc / 2000);
        fmt::print("hertz e = {}{} v = {}: rebound {:.5f}\n", e, dry ? " (dry)" : "", v,
                   r.rebound / v);
        EXPECT_NEAR(r.rebound / v, e, 2e-3 * e);
      }
}

// The Kuwabara-Kono law's restitution falls with the impact speed (the hertz law's damping
// keeps e independent of it). To first order in A, the energy lost along the elastic Hertz
// trajectory of F = k (delta^(3/2) + (3/2) A delta^(1/2) d delta/dt), k = (4/3) E* sqrt(R*),
// gives 1 - e = 3 (5/4)^(3/5) I A alpha^(2/5) v^(1/5) with alpha = k / m* and
// I = (2/5) B(3/5, 3/2) = 0.50450: 1 - e = 1.7302 A alpha^(2/5) v^(1/5) = (3/2) C1 (...), C1 =
// 1.15344 being Schwager & Poeschel's coefficient for A without the 3/2.
TEST(DemContacts, KuwabaraKonoRestitutionFallsWithSpeed) {
  const double m_star = 0.5 * kMass, r_star = 0.5 * kRadius;
  const double alpha = (4.0 / 3.0) * e_star() * std::sqrt(r_star) / m_star;
  const double tc1 = hertz_contact_time(m_star, r_star, e_star(), 1.0);
  const double a = 2e-3 * tc1;  // small dissipation: 1 - e of a few per cent
  std::vector<double> speeds{0.1, 1.0, 10.0}, loss;
  for (const double v : speeds) {
    const double tc = hertz_contact_time(m_star, r_star, e_star(), v);
    const Impact r = head_on(settings(NormalModel::hkk, TangentialModel::none),
                             material(1.0, 0.0, a), v, tc / 2000);
    const double e = r.rebound / v;
    const double predicted = 1.5 * 1.15344 * a * std::pow(alpha, 0.4) * std::pow(v, 0.2);
    fmt::print("hkk v = {}: e = {:.5f}, 1 - e = {:.5f} (leading order {:.5f})\n", v, e, 1 - e,
               predicted);
    loss.push_back(1.0 - e);
    EXPECT_NEAR(1.0 - e, predicted, 0.05 * predicted);
  }
  EXPECT_GT(loss[1], loss[0]);
  EXPECT_GT(loss[2], loss[1]);
  // The slope of log(1 - e) against log v is 1/5.
  EXPECT_NEAR(std::log(loss[2] / loss[0]) / std::log(speeds[2] / speeds[0]), 0.2, 0.01);
}

// DEM-06 in spirit: a sphere sliding without spin on a floor (Coulomb friction mu) slows and
// spins up until it rolls, at 5/7 of its initial speed, after t = 2 v0 / (7 mu g).
TEST(DemContacts, SlidingSphereEndsRollingAtFiveSevenths) {
  const double g = 9.81, mu = 0.3, v0 = 1.0;
  const GranularMaterial m = material(0.5, mu);
  WallSpec floor;
  floor.name = "floor";
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  floor.material = m;
  const ContactPairConstants c = combine_materials(m, m);
  // Resting overlap of a Hertz contact under m g.
  const double delta = std::pow(kMass * g / ((4.0 / 3.0) * c.e_star * std::sqrt(kRadius)), 2.0 / 3.0);
  System s = empty_system(200.0, false);
  s.box = Box({0, 0, 0}, {200, 10, 10}, {false, true, false});
  s.particles.add({10, 5, kRadius - delta}, {v0, 0, 0}, kMass, kRadius, 0, 1);
  const double tc = hertz_contact_time(kMass, kRadius, c.e_star, 0.01);
  Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin), m,
                     tc / 50, {floor}, {0, 0, -g});
  const double t_roll = 2 * v0 / (7 * mu * g);
  rig.sim->run(static_cast<std::uint64_t>(2.0 * t_roll / (tc / 50)), false);
  const auto& p = rig.sim->system().particles;
  fmt::print("sliding sphere: v = {:.5f} (5/7 = {:.5f}), omega r = {:.5f}\n", p.v[0].x,
             5.0 / 7.0 * v0, p.omega[0].y * kRadius);
  EXPECT_NEAR(p.v[0].x, 5.0 / 7.0 * v0, 0.01 * v0);
  EXPECT_NEAR(p.omega[0].y * kRadius, p.v[0].x, 0.01 * v0);
}

// Oblique impact on a wall. Sliding regime (large tangential speed): the tangential impulse is
// mu times the normal one throughout, so v_t drops by mu (1 + e) v_n and omega grows by
// 5 mu (1 + e) v_n / (2 r). Sticking regime (small tangential speed): the tangential impulse
// stays below mu times the normal one.
TEST(DemContacts, ObliqueImpactSlidingAndSticking) {
  const double mu = 0.2, e = 0.8, vn = 1.0;
  const GranularMaterial m = material(e, mu);
  WallSpec floor;
  floor.name = "floor";
  floor.point = {0, 0, 0};
  floor.normal = {0, 0, 1};
  floor.material = m;
  const ContactPairConstants c = combine_materials(m, m);
  const double tc = hertz_contact_time(kMass, kRadius, c.e_star, vn);
  for (const double vt : {3.0, 0.05}) {
    System s = empty_system(50.0, false);
    s.particles.add({5, 25, kRadius + 0.001}, {vt, 0, -vn}, kMass, kRadius, 0, 1);
    Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin), m,
                       tc / 1000, {floor});
    const auto& p = rig.sim->system().particles;
    while (!(p.v[0].z > 0 && p.x[0].z > kRadius + 0.01)) rig.sim->run(1, false);
    const double jn = kMass * (p.v[0].z + vn);  // normal impulse
    const double jt = kMass * (vt - p.v[0].x);  // tangential impulse (slows it)
    fmt::print("oblique vt/vn = {}: e = {:.4f}, J_t / J_n = {:.4f} (mu = {}), omega r = {:.4f}\n",
               vt / vn, p.v[0].z / vn, jt / jn, mu, p.omega[0].y * kRadius);
    if (vt > 1.0) {
      EXPECT_NEAR(jt / jn, mu, 0.01 * mu);
      // Rigid-body theory's lever arm is r; the contact point sits at r - delta/2, a shorter
      // arm at this impact's peak overlap (delta_max / r = 2.8%: an arm 1.4% shorter).
      EXPECT_NEAR(p.omega[0].y * kRadius, 2.5 * jt / kMass, 0.02 * 2.5 * jt / kMass);
    } else {
      EXPECT_LT(jt / jn, 0.9 * mu);
    }
  }
}

// Elastic frictionless spheres conserve kinetic + elastic energy through many collisions.
TEST(DemContacts, ElasticGasConservesEnergy) {
  System s = empty_system(12.0, true);
  const std::size_t n = 600;  // phi = 600 (pi/6) / 12^3 = 0.18
  std::size_t k = 0;
  for (int ix = 0; ix < 10 && k < n; ++ix)
    for (int iy = 0; iy < 10 && k < n; ++iy)
      for (int iz = 0; iz < 6 && k < n; ++iz, ++k) {
        const double phase = 0.7 * static_cast<double>(k);
        s.particles.add({0.6 + 1.2 * ix, 0.6 + 1.2 * iy, 0.6 + 2.0 * iz},
                        {std::sin(phase), std::cos(1.3 * phase), std::sin(2.1 * phase)}, kMass,
                        kRadius, 0, static_cast<std::int64_t>(k + 1));
      }
  const double tc = hertz_contact_time(0.5 * kMass, 0.5 * kRadius, e_star(), 2.0);
  Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::none),
                     material(1.0), tc / 100);
  auto energy = [&] {
    const ForceTally t = rig.sim->compute_forces({true, false});
    double ke = 0;
    const auto& p = rig.sim->system().particles;
    for (std::size_t i = 0; i < p.n_local(); ++i) ke += 0.5 * p.mass[i] * norm2(p.v[i]);
    return ke + t.energy;
  };
  const double e0 = energy();
  rig.sim->run(3000, false);
  const double e1 = energy();
  fmt::print("elastic gas: E0 = {:.8g}, E(3000 steps) = {:.8g}, relative change {:.3g}\n", e0, e1,
             (e1 - e0) / e0);
  EXPECT_NEAR(e1, e0, 1e-4 * e0);
}

// A free cluster of frictional, damped spheres conserves total momentum and angular momentum
// (orbital plus spin, I = 2/5 m r^2): every contact force and torque pair cancels.
TEST(DemContacts, FreeClusterConservesMomentumAndAngularMomentum) {
  System s = empty_system(30.0, false);
  std::int64_t tag = 1;
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy)
      for (int iz = 0; iz < 5; ++iz, ++tag) {
        const double phase = 0.37 * static_cast<double>(tag);
        const std::size_t i = s.particles.add(
            {12 + 0.97 * ix, 12 + 0.97 * iy, 12 + 0.97 * iz},
            {0.1 * std::sin(phase), 0.1 * std::cos(1.7 * phase), 0.1 * std::sin(2.3 * phase)},
            kMass, kRadius, 0, tag);
        s.particles.omega[i] = {std::cos(phase), std::sin(0.5 * phase), std::cos(3.1 * phase)};
      }
  const double tc = hertz_contact_time(0.5 * kMass, 0.5 * kRadius, e_star(), 0.5);
  Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin),
                     material(0.6, 0.5), tc / 50);
  auto momenta = [&] {
    const System& sys = rig.sim->system();
    const auto& p = sys.particles;
    Vec3 P, L;
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      const Vec3 x = sys.box.unwrap(p.x[i], p.image[i]);
      P += p.v[i] * p.mass[i];
      const Vec3 spin = p.omega[i] * (0.4 * p.mass[i] * p.radius[i] * p.radius[i]);
      L += cross(x, p.v[i] * p.mass[i]) + spin;
    }
    return std::array<Vec3, 2>{P, L};
  };
  const auto before = momenta();
  rig.sim->run(2000, false);
  const auto after = momenta();
  fmt::print("free cluster: |dP| = {:.3g}, |dL| = {:.3g}\n", norm(after[0] - before[0]),
             norm(after[1] - before[1]));
  EXPECT_LT(norm(after[0] - before[0]), 1e-11);
  EXPECT_LT(norm(after[1] - before[1]), 1e-9);
}

// A frictional bed settling under gravity onto a wall, stopped half-way, checkpointed and
// resumed in a fresh Simulation, ends bit-identical to the uninterrupted run (the tangential
// histories of sphere and wall contacts travel in the checkpoint).
TEST(DemContacts, ResumeWithContactHistoryIsExact) {
  auto build = [] {
    System s = empty_system(6.0, true);
    s.box = Box({0, 0, 0}, {6, 6, 20}, {true, true, false});
    std::int64_t tag = 1;
    for (int ix = 0; ix < 5; ++ix)
      for (int iy = 0; iy < 5; ++iy)
        for (int iz = 0; iz < 4; ++iz, ++tag)
          s.particles.add({0.6 + 1.15 * ix + 0.05 * iz, 0.6 + 1.15 * iy, 0.6 + 1.1 * iz},
                          {0.05 * std::sin(1.0 * tag), 0, 0}, kMass, kRadius, 0, tag);
    WallSpec floor;
    floor.name = "floor";
    floor.point = {0, 0, 0};
    floor.normal = {0, 0, 1};
    floor.material = material(0.5, 0.5);
    const double tc = hertz_contact_time(kMass, kRadius, e_star(), 1.0);
    Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin),
                       material(0.5, 0.5), tc / 50, {floor}, {0, 0, -1.0});
    return rig;
  };
  Rig whole = build();
  whole.sim->run(4000, false);

  Rig first = build();
  first.sim->run(2000, false);
  const std::vector<unsigned char> state = first.sim->save_state();
  Rig second = build();
  second.sim->load_state(state);
  second.sim->run(2000, false);

  const auto& a = whole.sim->system().particles;
  const auto& b = second.sim->system().particles;
  ASSERT_EQ(a.n_local(), b.n_local());
  // The contact forces are kept only by an evaluation that asks for them; this one does not
  // advance the histories, so the comparison below is unaffected.
  ForceFlags keep;
  keep.advance_history = false;
  keep.contact_forces = true;
  whole.sim->compute_forces(keep);
  std::size_t contacts = whole.pair->contacts(whole.sim->system(), whole.sim->neighbor_list()).size();
  EXPECT_GT(contacts, 20u);  // the test means something only with many histories
  for (std::size_t i = 0; i < a.n_local(); ++i) {
    EXPECT_EQ(a.tag[i], b.tag[i]);
    EXPECT_EQ(a.x[i], b.x[i]) << "tag " << a.tag[i];
    EXPECT_EQ(a.omega[i], b.omega[i]) << "tag " << a.tag[i];
  }
}

// The set-up force evaluation (before step 1) reads the tangential springs but does not
// stretch them: only time steps do, once each (LAMMPS's setup does the same). A contact
// sliding at step 0 has no history after setup() and one step's worth after one step.
TEST(DemContacts, SetupDoesNotAdvanceTangentialHistory) {
  System s = empty_system(10.0, false);
  const double overlap = 1e-3;
  s.particles.add({5.0 - kRadius + overlap / 2, 5, 5}, {0, 0.01, 0}, kMass, kRadius, 0, 1);
  s.particles.add({5.0 + kRadius - overlap / 2, 5, 5}, {0, -0.01, 0}, kMass, kRadius, 0, 2);
  const double dt = 1e-4;
  Rig rig = make_rig(std::move(s), settings(NormalModel::hertz, TangentialModel::mindlin),
                     material(0.5, 0.5), dt);
  EXPECT_EQ(rig.pair->history().n_active(), 0u);  // make_rig ran setup()
  rig.sim->run(1, false);
  ASSERT_EQ(rig.pair->history().n_active(), 1u);
  const Vec3 xi = rig.pair->history().find(1, 2);
  // One step of the relative tangential speed 0.02 (less the small change within the step).
  EXPECT_NEAR(norm(xi), 0.02 * dt, 0.02 * dt * 0.01);
}
