// The single-contact benchmarks of Chung & Ooi, "Benchmark tests for verifying discrete element
// modelling codes at particle impact level", Granular Matter 13, 643-656 (2011), as one
// impact runner through the whole engine (Simulation, GranularPair / Walls, NveSphere) and
// the analytic references: Hertz theory for the normal impacts, rigid-body impact with
// Coulomb friction and restitution for the oblique and spinning ones, and the shift that the
// Mindlin tangential compliance makes to the sliding threshold. Shared by the validation
// tests (tests/validation/test_chung_ooi.cpp) and the sweep driver
// (validation/chung_ooi/chung_ooi_sweep.cpp) so both run exactly the same set-up.
//
// Geometry: a wall is the plane z = 0 with normal +z (a "rigid plane": its Young's modulus is
// 1e6 times the sphere's, so E* and G* are the sphere's own to 1e-6); a sphere-sphere impact
// is along x. Tangential motion is along x for a wall, along y for two spheres; spins are set
// in the spheres' specs (rad/s).
//
// Rigid-body reference (derivation in docs/validation.md, "Chung & Ooi (2011) suite"):
// with n the contact normal (into sphere 1), w the relative velocity of the contact points
// (sphere 1 minus sphere 2 or wall), v_n = -w.n > 0 the approach speed and u0 the tangential
// part of w, the normal impulse on sphere 1 is J_n = (1 + e) m* v_n, m* = m1 m2 / (m1 + m2)
// (m* = m1 for a wall). A tangential impulse P_t changes the slip by P_t / m_t with
// 1/m_t = sum over the bodies of (1/m + R^2/I) = 3.5 / m* for solid spheres (I = 2/5 m R^2).
// Coulomb friction |P_t| <= mu J_n: the contact slides throughout when |u0| >= mu J_n / m_t =
// 3.5 mu (1 + e) v_n, and then P_t = -mu J_n u0/|u0|; otherwise the slip stops before the
// end (rigid bodies then roll) and P_t = -m_t u0.
//
// Mindlin compliance (Maw, Barber & Fawcett, Wear 38, 101 (1976); Thornton & Yin, Powder
// Technol. 65, 153 (1991)): while the contact slides, the tangential spring carries
// k_t xi = mu f_n. It keeps sliding as long as the stretching of the spring, k_t u, is at
// least the growth of the friction limit less the stiffening of the spring,
// mu (df_n/dt - f_n (dk_t/dt)/k_t). With Hertz f_n = (4/3) E* a delta and Mindlin
// k_t = 8 G* a (a = sqrt(R* delta)) both terms scale with a, and the condition becomes
// u >= mu (d delta/dt) / (3 kappa / 2), kappa = k_t/k_n = 4 G*/E*, at every instant. While
// unloading d delta/dt < 0: the contact still slides with a slightly reversed rigid-body
// slip, down to u = -mu e v_n 2/(3 kappa) at separation. So a compliant contact slides
// throughout from |u0| >= mu v_n (3.5 (1 + e) - 2 e / (3 kappa)) on, below the rigid-body
// threshold by mu e v_n 2/(3 kappa) (quasi-static and without damping: an estimate). Measured
// (docs/validation.md): as estimated for e = 1; a damped dry contact, whose force ends at a
// finite overlap, sticks in its last steps, which keeps the strict onset near the rigid one.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mesopart/integrators/nve_sphere.hpp"
#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/simulation/observer.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart::chung_ooi {

/// An isotropic elastic solid (Chung & Ooi's Table 1 values, as the published benchmark
/// inputs of Yade, pysph and Kratos use them).
struct Solid {
  const char* name;
  double young, poisson, density;
};
inline constexpr Solid glass{"glass", 4.8e10, 0.20, 2800};
inline constexpr Solid limestone{"limestone", 2.0e10, 0.25, 2500};
inline constexpr Solid al_alloy{"al_alloy", 7.0e10, 0.33, 2700};
inline constexpr Solid mg_alloy{"mg_alloy", 4.0e10, 0.35, 1800};
inline constexpr Solid al_oxide{"al_oxide", 3.8e11, 0.23, 4000};
inline constexpr Solid cast_iron{"cast_iron", 1.0e11, 0.25, 7000};
inline constexpr Solid steel{"steel", 2.08e11, 0.30, 7850};
inline constexpr Solid polyethylene{"polyethylene", 1.0e9, 0.40, 1400};
inline constexpr Solid copper{"copper", 1.2e11, 0.35, 8900};
inline constexpr Solid nylon{"nylon", 2.5e9, 0.40, 1000};

struct Sphere {
  double radius = 0.0;
  Solid solid = al_alloy;
  Vec3 x, v, omega;
  double mass() const { return solid.density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }
};

struct ImpactSpec {
  std::vector<Sphere> spheres;  ///< one with the wall, two without
  bool wall = false;            ///< the plane z = 0, normal +z
  double restitution = 1.0;
  double mu = 0.0;
  ContactSettings settings;     ///< default: Hertz + Mindlin, the library's defaults
  double steps_per_contact = 1000;  ///< dt = (elastic Hertz contact time) / this
  bool trace = false;               ///< keep the overlap and forces of every contact step
};

/// The impact's outcome, and a step-by-step audit of the friction force.
struct ImpactResult {
  std::vector<Vec3> v, omega;  ///< of each sphere after the impact
  Vec3 impulse;                ///< total contact impulse on sphere 0, m0 (v' - v)
  double dt = 0, duration = 0, max_overlap = 0, max_force = 0;
  std::size_t contact_steps = 0, sliding_steps = 0;
  std::size_t loaded_steps = 0;  ///< contact steps with f_n > 0 (a dry contact ends at f_n = 0)
  /// Largest f_t . v_t / (|f_t| |v_t|) over the sliding steps (<= 0: friction opposes slip).
  double worst_alignment = -1.0;
  /// Sliding steps with f_t . v_t > 0 (unloading micro-slip), and those of them in which
  /// f_n did not fall (must be none: chung_ooi.hpp, FrictionAudit).
  std::size_t along_slip_steps = 0, along_slip_not_unloading = 0;
  /// Largest | |f_t| - mu f_n | / (mu f_n) over the sliding steps (0: exactly Coulomb).
  double worst_coulomb = 0.0;
  /// Largest (|f_t| - mu f_n) / (mu f_n) over all contact steps (<= 0: never above Coulomb).
  double worst_excess = -1.0;
  /// With ImpactSpec::trace: time, overlap, f_n and |f_t| of every contact step.
  std::vector<double> trace_time, trace_overlap, trace_fn, trace_ft;
};

namespace detail {

/// Reads every contact record after each step's force evaluation.
class FrictionAudit final : public Observer {
 public:
  FrictionAudit(GranularPair* pair, Walls* walls, double mu, bool trace, ImpactResult& out)
      : Observer(1), pair_(pair), walls_(walls), mu_(mu), trace_(trace), out_(out) {}
  std::string name() const override { return "chung_ooi_audit"; }
  bool needs_contact_forces() const override { return true; }
  void observe(const Simulation& sim) override {
    const std::vector<ContactRecord> records =
        walls_ ? walls_->contacts(sim.system()) : pair_->contacts(sim.system(), sim.neighbor_list());
    for (const ContactRecord& r : records) {
      if (!(r.overlap > 0)) continue;
      ++out_.contact_steps;
      out_.max_overlap = std::max(out_.max_overlap, r.overlap);
      out_.max_force = std::max(out_.max_force, r.f_n);
      const double limit = mu_ * std::max(r.f_n, 0.0);
      const double ft = norm(r.f_t);
      if (limit > 0) {
        ++out_.loaded_steps;
        out_.worst_excess = std::max(out_.worst_excess, (ft - limit) / limit);
      }
      audit_sliding(r, limit, ft);
      if (trace_) {
        out_.trace_time.push_back(sim.system().time);
        out_.trace_overlap.push_back(r.overlap);
        out_.trace_fn.push_back(r.f_n);
        out_.trace_ft.push_back(ft);
      }
    }
  }

 private:
  /// A sliding contact carries exactly mu f_n. In gross sliding it points against the slip
  /// v_t the law saw. It may point along v_t only while the friction limit falls faster than
  /// the tangential spring relaxes (the spring, stretched the other way, releases: the
  /// slider slips against f_t while the contact points move along it; Mindlin's unloading
  /// micro-slip), so then f_n must be falling.
  void audit_sliding(const ContactRecord& r, double limit, double ft) {
    const double previous_fn = previous_fn_;
    previous_fn_ = r.f_n;
    if (!r.sliding || !(limit > 0)) return;
    ++out_.sliding_steps;
    out_.worst_coulomb = std::max(out_.worst_coulomb, std::abs(ft - limit) / limit);
    const double vt = norm(r.v_t);
    if (!(ft > 0 && vt > 0)) return;
    const double alignment = dot(r.f_t, r.v_t) / (ft * vt);
    out_.worst_alignment = std::max(out_.worst_alignment, alignment);
    if (alignment > 0) {
      ++out_.along_slip_steps;
      if (!(r.f_n < previous_fn)) ++out_.along_slip_not_unloading;
    }
  }
  GranularPair* pair_;
  Walls* walls_;
  double mu_;
  bool trace_;
  ImpactResult& out_;
  double previous_fn_ = 0.0;  // f_n of the contact at the previous step (one contact)
};

inline GranularMaterial material_of(const Solid& s, double e, double mu) {
  GranularMaterial m;
  m.young = s.young;
  m.poisson = s.poisson;
  m.restitution = e;
  m.mu_s = mu;
  m.mu_k = mu;
  return m;
}

}  // namespace detail

/// Pair constants of the spec's contact (sphere 0 with the wall or with sphere 1).
inline ContactPairConstants pair_constants(const ImpactSpec& spec) {
  const Sphere& a = spec.spheres.at(0);
  GranularMaterial ma = detail::material_of(a.solid, spec.restitution, spec.mu);
  GranularMaterial mb = spec.wall ? ma : detail::material_of(spec.spheres.at(1).solid,
                                                             spec.restitution, spec.mu);
  if (spec.wall) mb.young = 1e6 * ma.young;
  return combine_materials(ma, mb);
}

inline double effective_mass(const ImpactSpec& spec) {
  const double m0 = spec.spheres.at(0).mass();
  return spec.wall ? m0 : effective(m0, spec.spheres.at(1).mass());
}

inline double effective_radius(const ImpactSpec& spec) {
  const double r0 = spec.spheres.at(0).radius;
  return spec.wall ? r0 : effective(r0, spec.spheres.at(1).radius);
}

/// Unit contact normal into sphere 0.
inline Vec3 contact_normal(const ImpactSpec& spec) {
  if (spec.wall) return {0, 0, 1};
  const Vec3 d = spec.spheres[0].x - spec.spheres[1].x;
  return d * (1.0 / norm(d));
}

/// Approach speed of the centres along the normal (> 0 when approaching).
inline double approach_speed(const ImpactSpec& spec) {
  const Vec3 n = contact_normal(spec);
  const Vec3 v2 = spec.wall ? Vec3{} : spec.spheres[1].v;
  return -dot(spec.spheres[0].v - v2, n);
}

/// Elastic Hertz impact (Johnson 1985, sec. 11.4): peak overlap
/// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), peak force (4/3) E* sqrt(R*) delta_max^1.5,
/// duration 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) = 2.94328 delta_max / v (the
/// integral is (2/5) B(2/5, 1/2) = 1.4716376).
struct HertzImpact {
  double max_overlap, max_force, duration;
};
inline HertzImpact hertz_impact(double m_star, double r_star, double e_star, double v) {
  const double dmax = std::pow(15.0 * m_star * v * v / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  return {dmax, 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(dmax, 1.5),
          2.0 * 1.4716376 * dmax / v};
}

/// Rigid-body impact with Coulomb friction and restitution (header comment): the velocities
/// and spins after the impact, and whether the contact slid throughout.
struct RigidImpact {
  std::vector<Vec3> v, omega;
  Vec3 impulse;  ///< on sphere 0
  bool sliding = false;
};
inline RigidImpact rigid_impact(const ImpactSpec& spec) {
  const Vec3 n = contact_normal(spec);
  const std::size_t nb = spec.spheres.size();
  std::vector<Vec3> lever(nb);  // centre to contact point
  lever[0] = n * (-spec.spheres[0].radius);
  if (!spec.wall) lever[1] = n * spec.spheres[1].radius;
  auto contact_velocity = [&](std::size_t b) {
    return spec.spheres[b].v + cross(spec.spheres[b].omega, lever[b]);
  };
  const Vec3 w = spec.wall ? contact_velocity(0) : contact_velocity(0) - contact_velocity(1);
  const Vec3 u0 = w - n * dot(w, n);
  const double m_star = effective_mass(spec);
  const double jn = (1.0 + spec.restitution) * m_star * approach_speed(spec);
  const double m_t = m_star / 3.5;
  RigidImpact out;
  Vec3 pt;
  if (norm(u0) * m_t >= spec.mu * jn) {
    out.sliding = true;
    pt = u0 * (-spec.mu * jn / norm(u0));
  } else {
    pt = u0 * (-m_t);
  }
  out.impulse = n * jn + pt;
  for (std::size_t b = 0; b < nb; ++b) {
    const Sphere& s = spec.spheres[b];
    const Vec3 p = b == 0 ? out.impulse : out.impulse * -1.0;
    const double inertia = 0.4 * s.mass() * s.radius * s.radius;
    out.v.push_back(s.v + p * (1.0 / s.mass()));
    out.omega.push_back(s.omega + cross(lever[b], p) * (1.0 / inertia));
  }
  return out;
}

/// Initial tangential slip speed |u0| above which the contact slides throughout: rigid bodies
/// 3.5 mu (1 + e) v_n; Hertz-Mindlin, by the quasi-static estimate of the header comment,
/// lower by mu e v_n 2/(3 kappa), kappa = 4 G*/E*.
inline double rigid_sliding_threshold(const ImpactSpec& spec) {
  return 3.5 * spec.mu * (1.0 + spec.restitution) * approach_speed(spec);
}
inline double mindlin_sliding_threshold(const ImpactSpec& spec) {
  const ContactPairConstants c = pair_constants(spec);
  const double kappa = 4.0 * c.g_star / c.e_star;
  return rigid_sliding_threshold(spec) -
         spec.mu * spec.restitution * approach_speed(spec) * 2.0 / (3.0 * kappa);
}

/// Runs the impact through the engine until the spheres have parted (a gap of 1% of the
/// Hertz peak overlap, separating).
inline ImpactResult run_impact(const ImpactSpec& spec) {
  const std::size_t nb = spec.spheres.size();
  const ContactPairConstants c = pair_constants(spec);
  const double m_star = effective_mass(spec), r_star = effective_radius(spec);
  const double vn = approach_speed(spec);
  const HertzImpact h = hertz_impact(m_star, r_star, c.e_star, vn);

  System s;
  double rmax = 0, rmin = HUGE_VAL;
  for (const Sphere& b : spec.spheres) rmax = std::max(rmax, b.radius), rmin = std::min(rmin, b.radius);
  // A small box and a large skin keep the cell grid small: a contact lasts a few thousand
  // steps, in which the spheres move a fraction of their radius.
  const double half = 4.0 * rmax;
  s.box = Box({-half, -half, -half}, {half, half, half}, {false, false, false});
  s.constrained_dof = 0;
  std::vector<GranularMaterial> materials;
  for (std::size_t b = 0; b < nb; ++b) {
    const Sphere& sp = spec.spheres[b];
    s.species.add({sp.solid.name + std::to_string(b), sp.mass(), sp.radius});
    materials.push_back(detail::material_of(sp.solid, spec.restitution, spec.mu));
    const std::size_t i = s.particles.add(sp.x, sp.v, sp.mass(), sp.radius,
                                          static_cast<int>(b), static_cast<std::int64_t>(b + 1));
    s.particles.omega[i] = sp.omega;
  }
  ImpactResult out;
  out.dt = h.duration / spec.steps_per_contact;
  s.dt = out.dt;
  auto sim = std::make_unique<Simulation>(std::move(s));
  GranularPair* pair = nullptr;
  Walls* walls = nullptr;
  const std::vector<bool> frozen(nb, false);
  if (spec.wall) {
    WallSpec floor;
    floor.name = "plane";
    floor.point = {0, 0, 0};
    floor.normal = {0, 0, 1};
    floor.material = materials[0];
    floor.material.young = 1e6 * materials[0].young;
    auto w = std::make_unique<Walls>(spec.settings, materials, frozen, std::vector<WallSpec>{floor});
    walls = w.get();
    sim->add_interaction(std::move(w));
  } else {
    auto p = std::make_unique<GranularPair>(spec.settings, materials, frozen);
    pair = p.get();
    sim->add_interaction(std::move(p));
  }
  sim->set_integrator(std::make_unique<NveSphere>());
  sim->neighbor_list().set_skin(0.5 * rmin);
  sim->add_observer(std::make_unique<detail::FrictionAudit>(pair, walls, spec.mu, spec.trace, out));
  sim->setup();

  const auto& p = sim->system().particles;
  auto index = [&](std::int64_t tag) {  // locals may be re-sorted: find them by tag
    for (std::size_t i = 0; i < p.n_local(); ++i)
      if (p.tag[i] == tag) return i;
    return std::size_t{0};
  };
  const Vec3 n = contact_normal(spec);
  const auto max_steps = static_cast<std::uint64_t>(100 * spec.steps_per_contact);
  bool touched = false;
  for (std::uint64_t step = 0; step < max_steps; ++step) {
    sim->run(1, false);
    const std::size_t a = index(1);
    double gap, separating;
    if (spec.wall) {
      gap = p.x[a].z - p.radius[a];
      separating = p.v[a].z;
    } else {
      const std::size_t b = index(2);
      gap = norm(p.x[a] - p.x[b]) - p.radius[a] - p.radius[b];
      separating = dot(p.v[a] - p.v[b], n);
    }
    if (gap < 0) touched = true;
    // Apart, no force acts any more: the velocities and spins are final.
    if (touched && gap > 0.01 * h.max_overlap && separating > 0) break;
  }
  out.duration = static_cast<double>(out.contact_steps) * out.dt;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t i = index(static_cast<std::int64_t>(b + 1));
    out.v.push_back(p.v[i]);
    out.omega.push_back(p.omega[i]);
  }
  out.impulse = (out.v[0] - spec.spheres[0].v) * spec.spheres[0].mass();
  return out;
}

/// J_t / (mu J_n) of sphere 0's impulse: 1 when the contact slid throughout.
inline double friction_ratio(const ImpactSpec& spec, const ImpactResult& r) {
  const Vec3 n = contact_normal(spec);
  const double jn = dot(r.impulse, n);
  return norm(r.impulse - n * jn) / (spec.mu * jn);
}

/// The smallest parameter in [lo, hi] (bisection, to (hi - lo) 2^-iterations) at which the
/// impact of make(parameter) slides throughout, J_t >= (1 - tol) mu J_n. The slip grows with
/// the parameter; lo must stick and hi slide.
template <class Make>
double sliding_onset(Make make, double lo, double hi, int iterations = 20, double tol = 1e-6) {
  for (int k = 0; k < iterations; ++k) {
    const double mid = 0.5 * (lo + hi);
    const ImpactSpec spec = make(mid);
    (friction_ratio(spec, run_impact(spec)) >= 1.0 - tol ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

/// A sphere of `radius` just above the plane (gap: 5% of the Hertz peak overlap), moving at
/// (v_t, 0, -v_n) and spinning at omega_y about y. The slip of its contact point is
/// v_t - R omega_y along x.
inline ImpactSpec sphere_on_plane(const Solid& solid, double radius, double vn, double vt,
                                  double omega_y, double e, double mu) {
  ImpactSpec spec;
  spec.wall = true;
  spec.restitution = e;
  spec.mu = mu;
  Sphere s;
  s.radius = radius;
  s.solid = solid;
  s.v = {vt, 0, -vn};
  s.omega = {0, omega_y, 0};
  spec.spheres = {s};
  const ContactPairConstants c = pair_constants(spec);
  const double dmax = hertz_impact(s.mass(), radius, c.e_star, vn).max_overlap;
  spec.spheres[0].x = {0, 0, radius + 0.05 * dmax};
  return spec;
}

/// Two spheres meeting head-on along x (sphere 0 at -x moving +x at v0, sphere 1 at +x
/// moving at -v1), with spins about z: the contact slip is (R0 omega0_z + R1 omega1_z) along
/// y (parallel spins add, antiparallel ones of equal R omega cancel).
inline ImpactSpec two_spheres(const Solid& solid, double r0, double r1, double v0, double v1,
                              double omega0_z, double omega1_z, double e, double mu) {
  ImpactSpec spec;
  spec.restitution = e;
  spec.mu = mu;
  Sphere a, b;
  a.radius = r0;
  b.radius = r1;
  a.solid = b.solid = solid;
  a.v = {v0, 0, 0};
  b.v = {-v1, 0, 0};
  a.omega = {0, 0, omega0_z};
  b.omega = {0, 0, omega1_z};
  a.x = {-r0, 0, 0};
  b.x = {r1, 0, 0};
  spec.spheres = {a, b};
  const ContactPairConstants c = pair_constants(spec);
  const double dmax = hertz_impact(effective_mass(spec), effective_radius(spec), c.e_star,
                                   v0 + v1)
                          .max_overlap;
  spec.spheres[0].x.x -= 0.025 * dmax;
  spec.spheres[1].x.x += 0.025 * dmax;
  return spec;
}

}  // namespace mesopart::chung_ooi
