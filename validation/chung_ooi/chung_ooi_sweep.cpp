// Sweeps of the Chung & Ooi (2011) single-contact benchmarks through the whole engine, for
// validation/chung_ooi/run.sh: each test's parameter (restitution, incident angle, tangential
// velocity, spin) over the paper's range, with the rigid-body (or Hertz) reference at every
// point, written as CSV files into the directory given as the argument. The set-ups and the
// references are those of tests/validation/chung_ooi.hpp (shared with the validation tests).
// Usage: chung_ooi_sweep OUT_DIR
#include <fmt/format.h>
#include <fmt/os.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "chung_ooi.hpp"

using namespace mesopart;
using namespace mesopart::chung_ooi;

namespace {

constexpr double kPi = std::numbers::pi;

/// Normal impacts of tests 1 and 2: peak overlap, peak force, duration against Hertz, and the
/// force-overlap curve of each.
void normal_impacts(const std::filesystem::path& dir) {
  auto summary = fmt::output_file((dir / "test12_hertz.csv").string());
  summary.print("test,material,max_overlap,max_overlap_hertz,max_force,max_force_hertz,"
                "duration,duration_hertz,rebound_ratio\n");
  auto curve = fmt::output_file((dir / "test12_force_overlap.csv").string());
  curve.print("test,material,time,overlap,force\n");
  struct Case {
    int test;
    ImpactSpec spec;
  };
  std::vector<Case> cases;
  for (const Solid& s : {glass, limestone})
    cases.push_back({1, two_spheres(s, 0.01, 0.01, 10.0, 10.0, 0, 0, 1.0, 0.0)});
  for (const Solid& s : {al_alloy, mg_alloy})
    cases.push_back({2, sphere_on_plane(s, 0.1, 0.2, 0, 0, 1.0, 0.0)});
  for (Case& c : cases) {
    c.spec.trace = true;
    c.spec.steps_per_contact = 2000;
    const ImpactResult r = run_impact(c.spec);
    const HertzImpact h = hertz_impact(effective_mass(c.spec), effective_radius(c.spec),
                                       pair_constants(c.spec).e_star, approach_speed(c.spec));
    const Vec3 n = contact_normal(c.spec);
    const double after = dot(r.v[0] - (c.spec.wall ? Vec3{} : r.v[1]), n);
    summary.print("{},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", c.test,
                  c.spec.spheres[0].solid.name, r.max_overlap, h.max_overlap, r.max_force,
                  h.max_force, r.duration, h.duration, after / approach_speed(c.spec));
    for (std::size_t k = 0; k < r.trace_time.size(); k += 10)
      curve.print("{},{},{:.8g},{:.8g},{:.8g}\n", c.test, c.spec.spheres[0].solid.name,
                  r.trace_time[k], r.trace_overlap[k], r.trace_fn[k]);
  }
}

/// Test 3: the restitution measured against the one asked for, for dry contacts (the
/// default) and for damping that may pull.
void restitution(const std::filesystem::path& dir) {
  auto out = fmt::output_file((dir / "test3_restitution.csv").string());
  out.print("material,e_input,e_measured,e_measured_attracting\n");
  for (const Solid& s : {al_oxide, cast_iron})
    for (int k = 1; k <= 20; ++k) {
      const double e = 0.05 * k;
      ImpactSpec spec = sphere_on_plane(s, 0.0025, 3.9, 0, 0, e, 0.0);
      const double dry = run_impact(spec).v[0].z / 3.9;
      spec.settings.limit_damping = false;
      const double attracting = run_impact(spec).v[0].z / 3.9;
      out.print("{},{:.4f},{:.8g},{:.8g}\n", s.name, e, dry, attracting);
    }
}

/// One row of an oblique sphere-plane impact: the measured and rigid-body rebound, tangential
/// restitution, spin, and friction ratio.
void oblique_row(fmt::ostream& out, const std::string& lead, const ImpactSpec& spec) {
  const ImpactResult r = run_impact(spec);
  const RigidImpact rb = rigid_impact(spec);
  const Sphere& s = spec.spheres[0];
  auto et = [&](const Vec3& v) { return s.v.x != 0 ? v.x / s.v.x : 0.0; };
  // Rebound angle of the contact patch (Chung & Ooi's Fig. 9c; Yade's definition): the
  // contact point's tangential velocity over the normal rebound speed.
  auto rebound = [&](const Vec3& v, const Vec3& w) {
    return std::atan2(v.x - s.radius * w.y, v.z) * 180.0 / kPi;
  };
  const double rigid_ratio = std::abs(rb.impulse.x) / (spec.mu * rb.impulse.z);
  out.print("{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{}\n",
            lead, et(r.v[0]), et(rb.v[0]), r.omega[0].y, rb.omega[0].y,
            rebound(r.v[0], r.omega[0]), rebound(rb.v[0], rb.omega[0]), r.v[0].x, rb.v[0].x,
            friction_ratio(spec, r), rigid_ratio, rb.sliding ? 1 : 0);
}

constexpr const char* kObliqueColumns =
    "e_t,e_t_rigid,omega,omega_rigid,rebound_deg,rebound_deg_rigid,v_t_after,"
    "v_t_after_rigid,friction_ratio,friction_ratio_rigid,rigid_sliding\n";

/// Test 4: |v| = 3.9 m/s at incident angles 1-89 degrees (from the normal).
void oblique_angles(const std::filesystem::path& dir, fmt::ostream& thresholds) {
  auto out = fmt::output_file((dir / "test4_angles.csv").string());
  out.print("material,angle_deg,{}", kObliqueColumns);
  for (const Solid& s : {al_oxide, al_alloy}) {
    auto make = [&](double deg) {
      const double a = deg * kPi / 180.0;
      return sphere_on_plane(s, 0.0025, 3.9 * std::cos(a), 3.9 * std::sin(a), 0, 0.98, 0.092);
    };
    for (int deg = 1; deg <= 89; deg += 2) oblique_row(out, fmt::format("{},{}", s.name, deg), make(deg));
    const ImpactSpec ref = make(45);
    const double vn = approach_speed(ref);
    const double onset = sliding_onset(make, 1.0, 60.0, 20, 1e-3);
    const double a = onset * kPi / 180.0;
    // Thresholds as tan(angle) = v_t / v_n.
    const double strict = std::tan(sliding_onset(make, 1.0, 60.0) * kPi / 180.0);
    thresholds.print("4,{},tan_angle,{:.6f},{:.6f},{:.6f},{:.6f}\n", s.name,
                     rigid_sliding_threshold(ref) / vn, mindlin_sliding_threshold(ref) / vn,
                     std::tan(a), strict);
  }
}

/// Test 5: v_n = 5 m/s, v_t = psi mu v_n, psi = 0.1-14 (mu = 0.3, e = 1, R = 10 um).
void oblique_tangential(const std::filesystem::path& dir, fmt::ostream& thresholds) {
  auto out = fmt::output_file((dir / "test5_tangential.csv").string());
  out.print("material,psi,{}", kObliqueColumns);
  for (const Solid& s : {steel, polyethylene}) {
    auto make = [&](double psi) { return sphere_on_plane(s, 1e-5, 5.0, psi * 0.3 * 5.0, 0, 1.0, 0.3); };
    for (int k = 1; k <= 70; ++k) oblique_row(out, fmt::format("{},{:.2f}", s.name, 0.2 * k), make(0.2 * k));
    const ImpactSpec ref = make(1.0);
    const double scale = 0.3 * 5.0;
    thresholds.print("5,{},psi,{:.6f},{:.6f},{:.6f},{:.6f}\n", s.name,
                     rigid_sliding_threshold(ref) / scale, mindlin_sliding_threshold(ref) / scale,
                     sliding_onset(make, 1.0, 10.0, 20, 1e-3), sliding_onset(make, 1.0, 10.0));
  }
}

/// Test 6: a sphere spinning at omega_0 about y hits the plane normally (v_n = 0.2 m/s,
/// R = 0.1 m, e = 0.5, mu = 0.4).
void spinning_on_plane(const std::filesystem::path& dir, fmt::ostream& thresholds) {
  auto out = fmt::output_file((dir / "test6_spin.csv").string());
  out.print("material,omega0,{}", kObliqueColumns);
  for (const Solid& s : {al_alloy, nylon}) {
    auto make = [&](double w) { return sphere_on_plane(s, 0.1, 0.2, 0, w, 0.5, 0.4); };
    for (int k = 0; k <= 60; ++k) {
      const double w = 0.175 * std::pow(22.0 / 0.175, k / 60.0);
      // e_t is undefined without an initial v_t: the driver writes 0 there.
      oblique_row(out, fmt::format("{},{:.5f}", s.name, w), make(w));
    }
    const ImpactSpec ref = make(1.0);
    thresholds.print("6,{},omega0,{:.6f},{:.6f},{:.6f},{:.6f}\n", s.name,
                     rigid_sliding_threshold(ref) / 0.1, mindlin_sliding_threshold(ref) / 0.1,
                     sliding_onset(make, 0.5, 10.0, 20, 1e-3), sliding_onset(make, 0.5, 10.0));
  }
}

/// Tests 7 and 8: two spheres along x (v_n = 0.2 m/s each way for 7, sphere 0 at 0.2 m/s
/// onto a resting sphere five times larger for 8), sphere 0 (and for 7 sphere 1, parallel or
/// antiparallel) spinning about z.
void two_sphere_spins(const std::filesystem::path& dir, fmt::ostream& thresholds) {
  auto out = fmt::output_file((dir / "test78_spins.csv").string());
  out.print("test,material,spins,omega0,v0_y,v0_y_rigid,omega0_after,omega0_after_rigid,v1_y,"
            "v1_y_rigid,omega1_after,omega1_after_rigid,friction_ratio\n");
  struct Case {
    int test;
    Solid solid;
    const char* spins;
  };
  const std::vector<Case> cases{{7, al_alloy, "parallel"},     {7, copper, "parallel"},
                                {7, al_alloy, "antiparallel"}, {7, copper, "antiparallel"},
                                {8, al_alloy, "single"},       {8, nylon, "single"}};
  for (const Case& c : cases) {
    auto make = [&](double w) {
      if (c.test == 8) return two_spheres(c.solid, 0.1, 0.5, 0.2, 0.0, w, 0.0, 0.5, 0.4);
      const double w1 = std::string(c.spins) == "parallel" ? w : -w;
      return two_spheres(c.solid, 0.1, 0.1, 0.2, 0.2, w, w1, 0.5, 0.4);
    };
    for (int k = 0; k <= 40; ++k) {
      const double w = 0.175 * std::pow(22.0 / 0.175, k / 40.0);
      const ImpactSpec spec = make(w);
      const ImpactResult r = run_impact(spec);
      const RigidImpact rb = rigid_impact(spec);
      const double ratio = std::string(c.spins) == "antiparallel" ? 0.0 : friction_ratio(spec, r);
      out.print("{},{},{},{:.5f},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n",
                c.test, c.solid.name, c.spins, w, r.v[0].y, rb.v[0].y, r.omega[0].z,
                rb.omega[0].z, r.v[1].y, rb.v[1].y, r.omega[1].z, rb.omega[1].z, ratio);
    }
    if (std::string(c.spins) == "antiparallel") continue;
    // Threshold in omega_0: the slip is (R0 + R1 or R0) omega_0.
    const ImpactSpec ref = make(1.0);
    const double per_omega = c.test == 7 ? 0.2 : 0.1;
    thresholds.print("{},{},omega0,{:.6f},{:.6f},{:.6f},{:.6f}\n", c.test, c.solid.name,
                     rigid_sliding_threshold(ref) / per_omega,
                     mindlin_sliding_threshold(ref) / per_omega,
                     sliding_onset(make, 0.5, 10.0, 20, 1e-3), sliding_onset(make, 0.5, 10.0));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: chung_ooi_sweep OUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    normal_impacts(dir);
    restitution(dir);
    auto thresholds = fmt::output_file((dir / "thresholds.csv").string());
    // measured: onset of J_t >= (1 - 1e-3) mu J_n; measured_strict: of J_t >= (1 - 1e-6) mu J_n.
    thresholds.print("test,material,measure,rigid,mindlin_estimate,measured,measured_strict\n");
    oblique_angles(dir, thresholds);
    oblique_tangential(dir, thresholds);
    spinning_on_plane(dir, thresholds);
    two_sphere_spins(dir, thresholds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chung_ooi_sweep: %s\n", e.what());
    return 1;
  }
  return 0;
}
