// Walls: a sphere pressed into a wall gets exactly contact_force() of the hand-computed state
// (and the wall the opposite force); drops onto a wall reproduce the hooke restitution and the
// Hertz impact (speed, duration, peak force); a sphere under gravity settles at m g / k_n;
// moving walls move and push with their velocity; the tangential history survives sorting
// and checkpoints; check() names the culprits; 1 and 2 threads give the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/core/random.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/interactions/gravity.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

GranularMaterial material(double young, double poisson, double restitution, double mu = 0.0) {
  GranularMaterial m;
  m.young = young;
  m.poisson = poisson;
  m.restitution = restitution;
  m.mu_s = mu;
  m.mu_k = mu;
  return m;
}

WallSpec wall(const std::string& name, Vec3 point, Vec3 normal, GranularMaterial m) {
  WallSpec w;
  w.name = name;
  w.point = point;
  w.normal = normal;
  w.material = m;
  return w;
}

ContactSettings hooke(double kn, TangentialModel t = TangentialModel::none) {
  ContactSettings s;
  s.normal = NormalModel::hooke;
  s.tangential = t;
  s.kn = kn;
  return s;
}

System bounded_system(Vec3 lo, Vec3 hi, double dt) {
  System s;
  s.box = Box(lo, hi, {false, false, false});
  s.dt = dt;
  return s;
}

ForceTally compute(Interaction& inter, System& s, ForceFlags flags = {}) {
  s.particles.zero_forces();
  ForceTally tally;
  inter.compute(s, NeighborList{}, flags, tally);
  return tally;
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

/// What one sphere-wall contact should give, written out from the conventions of
/// contact_model.hpp (wall = partner of infinite radius and mass).
struct Expected {
  Vec3 force, torque;
  double delta = 0.0;
};
Expected expected_contact(const ContactSettings& s, const GranularMaterial& particle,
                          const GranularMaterial& wall_material, Vec3 x, Vec3 v, Vec3 omega,
                          double r, double m, Vec3 wall_point, Vec3 unit_normal, Vec3 wall_velocity,
                          double dt) {
  Expected e;
  e.delta = r - dot(x - wall_point, unit_normal);
  if (!(e.delta > 0)) return e;
  const Vec3 arm = unit_normal * (-(r - 0.5 * e.delta));
  const Vec3 v_rel = v + cross(omega, arm) - wall_velocity;
  ContactState k;
  k.overlap = e.delta;
  k.r_star = r;
  k.m_star = m;
  k.v_n = dot(v_rel, unit_normal);
  k.v_t = v_rel - unit_normal * k.v_n;
  Vec3 xi{};
  const ContactForce cf =
      contact_force(s, combine_materials(particle, wall_material), k, unit_normal, xi, dt);
  e.force = unit_normal * cf.f_n + cf.f_t;
  e.torque = cross(arm, e.force);
  return e;
}

}  // namespace

TEST(Walls, PressedSphereGetsContactForceAndTorque) {
  const GranularMaterial pm = material(5e7, 0.3, 0.6, 0.5);
  const GranularMaterial wm = material(2e8, 0.25, 0.8, 0.3);
  ContactSettings s;  // hertz + mindlin
  const double r = 0.01, m = 2e-3, dt = 1e-6;
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, dt);
  const Vec3 x{0.1, 0.2, 0.0095}, v{0.3, -0.1, -0.2}, omega{1.0, 2.0, -3.0};
  sys.particles.add(x, v, m, r, 0, 42);
  sys.particles.omega[0] = omega;
  Walls walls(s, {pm}, {}, {wall("floor", {5.0, -3.0, 0.0}, {0, 0, 2.0}, wm)});
  const ForceTally tally = compute(walls, sys, {true, true});

  const Expected e = expected_contact(s, pm, wm, x, v, omega, r, m, {5, -3, 0}, {0, 0, 1}, {}, dt);
  ASSERT_NEAR(e.delta, 5e-4, 1e-15);
  const double scale = norm(e.force);
  ASSERT_GT(scale, 1.0);
  ASSERT_GT(norm(Vec3{e.force.x, e.force.y, 0}), 0.01 * scale);  // friction acts too
  expect_vec_near(sys.particles.f[0], e.force, 1e-12 * scale, "force");
  expect_vec_near(sys.particles.torque[0], e.torque, 1e-12 * scale * r, "torque");
  expect_vec_near(walls.wall_forces()[0], -e.force, 1e-12 * scale, "wall force");
  EXPECT_EQ(walls.contact_counts()[0], 1u);
  // Elastic energy (8/15) E* sqrt(R*) delta^(5/2); no virial from an external wall.
  const double e_star = combine_materials(pm, wm).e_star;
  EXPECT_NEAR(tally.energy, 8.0 / 15.0 * e_star * std::sqrt(r) * std::pow(e.delta, 2.5),
              1e-12 * tally.energy);
  EXPECT_GT(tally.energy, 0.0);
  EXPECT_EQ(tally.virial, Mat3{});

  const std::vector<ContactRecord> c = walls.contacts(sys);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].tag_i, 42);
  EXPECT_EQ(c[0].partner, -1);
  EXPECT_NEAR(c[0].overlap, 5e-4, 1e-15);
  expect_vec_near(c[0].point, {0.1, 0.2, -0.5 * 5e-4 + 0.0}, 1e-15, "contact point");
  EXPECT_EQ(c[0].normal, (Vec3{0, 0, 1}));
}

TEST(Walls, SeveralParticlesSeveralWalls) {
  // A unit cube of six walls plus one tilted wall across a corner, and particles touching
  // none, one, two or three of them.
  const GranularMaterial pm = material(1e6, 0.3, 0.7, 0.4), pm2 = material(3e6, 0.2, 0.9, 0.2);
  std::vector<WallSpec> ws = {wall("x_lo", {0, 0, 0}, {1, 0, 0}, material(1e7, 0.3, 0.5)),
                              wall("x_hi", {1, 0, 0}, {-1, 0, 0}, material(2e7, 0.3, 0.6, 0.1)),
                              wall("y_lo", {0, 0, 0}, {0, 1, 0}, material(3e7, 0.3, 0.7)),
                              wall("y_hi", {0, 1, 0}, {0, -1, 0}, material(4e7, 0.3, 0.8)),
                              wall("z_lo", {0, 0, 0}, {0, 0, 1}, material(5e7, 0.3, 0.9, 0.2)),
                              wall("z_hi", {0, 0, 1}, {0, 0, -1}, material(6e7, 0.3, 1.0)),
                              wall("tilted", {0.0, 0.0, 0.5}, {1, 1, 0}, material(7e7, 0.3, 0.4))};
  ContactSettings s;
  s.normal = NormalModel::hertz;
  s.tangential = TangentialModel::mindlin;
  const double dt = 1e-5;
  System sys = bounded_system({0, 0, 0}, {1, 1, 1}, dt);
  // Touching: none; x_lo; x_hi + y_hi; x_hi + y_hi + z_hi; x_lo + y_lo + z_lo + tilted; z_lo.
  const std::vector<Vec3> xs = {{0.5, 0.5, 0.5},     {0.048, 0.5, 0.5},   {0.955, 0.96, 0.5},
                                {0.96, 0.97, 0.955}, {0.06, 0.05, 0.045}, {0.5, 0.5, 0.04}};
  const std::vector<double> rs = {0.05, 0.05, 0.05, 0.05, 0.08, 0.05};
  for (std::size_t i = 0; i < xs.size(); ++i) {
    sys.particles.add(xs[i], {0.1 * i, -0.2, 0.3 - 0.1 * i}, 1e-3 * (1 + i), rs[i],
                      static_cast<int>(i % 2), static_cast<std::int64_t>(100 + i));
    sys.particles.omega[i] = {2.0 - i, 0.5 * i, 1.0};
  }
  Walls walls(s, {pm, pm2}, {}, ws);
  compute(walls, sys);

  std::vector<Vec3> wall_force(ws.size());
  std::vector<std::size_t> count(ws.size(), 0);
  std::size_t touching_particles = 0, multi = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    Vec3 f{}, t{};
    int touches = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) {
      const Vec3 n = ws[k].normal / norm(ws[k].normal);
      const Expected e = expected_contact(s, i % 2 ? pm2 : pm, ws[k].material, xs[i],
                                          sys.particles.v[i], sys.particles.omega[i], rs[i],
                                          sys.particles.mass[i], ws[k].point, n, {}, dt);
      if (!(e.delta > 0)) continue;
      ++touches;
      f += e.force;
      t += e.torque;
      wall_force[k] -= e.force;
      ++count[k];
    }
    touching_particles += touches > 0;
    multi += touches >= 2;
    const double scale = std::max(1.0, norm(f));
    expect_vec_near(sys.particles.f[i], f, 1e-12 * scale, "particle force");
    expect_vec_near(sys.particles.torque[i], t, 1e-12 * scale, "particle torque");
  }
  EXPECT_EQ(touching_particles, 5u);
  EXPECT_EQ(multi, 3u);  // edges and corners touch two to four walls at once
  for (std::size_t k = 0; k < ws.size(); ++k) {
    expect_vec_near(walls.wall_forces()[k], wall_force[k],
                    1e-12 * std::max(1.0, norm(wall_force[k])), ws[k].name.c_str());
    EXPECT_EQ(walls.contact_counts()[k], count[k]) << ws[k].name;
  }
  EXPECT_EQ(walls.contact_counts()[6], 1u);  // the tilted wall touches the corner sphere
  // Newton's third law between the particles and the walls.
  Vec3 sum_particles{}, sum_walls{};
  for (const Vec3& f : sys.particles.f) sum_particles += f;
  for (const Vec3& f : walls.wall_forces()) sum_walls += f;
  expect_vec_near(sum_particles + sum_walls, {}, 1e-10 * norm(sum_particles), "sum");
  EXPECT_EQ(walls.contacts(sys).size(),
            count[0] + count[1] + count[2] + count[3] + count[4] + count[5] + count[6]);
}

namespace {

/// Drops one sphere onto the floor z = 0 at speed `speed` (no gravity) and integrates with
/// velocity Verlet until it has left the wall again.
struct DropResult {
  double rebound_speed = 0.0;
  double contact_time = 0.0;
  double peak_force = 0.0;
};
DropResult drop(const ContactSettings& s, const GranularMaterial& pm, const GranularMaterial& wm,
                double m, double r, double speed, double dt) {
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, dt);
  sys.particles.add({0, 0, r + 2 * speed * dt}, {0, 0, -speed}, m, r, 0, 0);
  Walls walls(s, {pm}, {}, {wall("floor", {0, 0, 0}, {0, 0, 1}, wm)});
  ParticleData& p = sys.particles;
  compute(walls, sys);
  DropResult out;
  bool touched = false;
  for (int step = 0; step < 10000000; ++step) {
    p.v[0] += p.f[0] * (0.5 * dt / m);
    p.x[0] += p.v[0] * dt;
    sys.time += dt;
    compute(walls, sys);
    p.v[0] += p.f[0] * (0.5 * dt / m);
    const bool in_contact = walls.contact_counts()[0] > 0;
    if (in_contact) {
      touched = true;
      out.contact_time += dt;
      out.peak_force = std::max(out.peak_force, p.f[0].z);
    } else if (touched) {
      break;
    }
  }
  out.rebound_speed = p.v[0].z;
  return out;
}

}  // namespace

TEST(Walls, HookeDropGivesTheRestitution) {
  for (const double e : {0.3, 0.7}) {
    const GranularMaterial pm = material(1e7, 0.3, e), wm = material(1e9, 0.2, e);
    const double m = 1e-3, r = 0.005, kn = 1e4, speed = 0.8;
    const double zeta = combine_materials(pm, wm).zeta;
    const double t_c = hooke_contact_time(kn, m, zeta);
    // The closed-form damping and contact time are those of a contact that may pull.
    ContactSettings attracting = hooke(kn, TangentialModel::linear);
    attracting.limit_damping = false;
    const DropResult d = drop(attracting, pm, wm, m, r, speed, t_c / 5000);
    const double expected = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(expected, e, 1e-12);
    EXPECT_NEAR(d.rebound_speed / speed, e, 1e-3) << "e = " << e;
    EXPECT_NEAR(d.contact_time, t_c, 1e-3 * t_c);
    // A dry contact (the default), with its calibrated damping, at the same restitution.
    const DropResult dry = drop(hooke(kn, TangentialModel::linear), pm, wm, m, r, speed, t_c / 5000);
    EXPECT_NEAR(dry.rebound_speed / speed, e, 1e-3) << "e = " << e;
  }
}

TEST(Walls, ElasticHertzDropMatchesHertzTheory) {
  // A glass-like bead on a stiffer wall; E* mixes both materials.
  const GranularMaterial pm = material(1e7, 0.3, 1.0), wm = material(3e7, 0.25, 1.0);
  const double r = 1e-3, m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2500.0, speed = 0.5;
  const double e_star = combine_materials(pm, wm).e_star;
  ASSERT_NEAR(e_star, 1.0 / ((1 - 0.09) / 1e7 + (1 - 0.0625) / 3e7), 1e-6);
  const double t_c = hertz_contact_time(m, r, e_star, speed);
  ContactSettings s;  // hertz + mindlin (no tangential motion here)
  const DropResult d = drop(s, pm, wm, m, r, speed, t_c / 2000);
  EXPECT_NEAR(d.rebound_speed, speed, 1e-6 * speed);
  EXPECT_NEAR(d.contact_time, t_c, 0.01 * t_c);
  const double peak = hertz_peak_force(m, r, e_star, speed);
  EXPECT_NEAR(d.peak_force, peak, 0.01 * peak);
}

TEST(Walls, SphereUnderGravitySettlesAtWeightOverStiffness) {
  const double m = 1e-5, r = 1e-3, kn = 10.0, g = 9.81;
  const GranularMaterial pm = material(1e7, 0.3, 0.3), wm = material(1e7, 0.3, 0.3);
  const double t_c = hooke_contact_time(kn, m, combine_materials(pm, wm).zeta);
  const double dt = t_c / 50;
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, dt);
  sys.particles.add({0, 0, r}, {}, m, r, 0, 0);
  Walls walls(hooke(kn, TangentialModel::linear), {pm}, {}, {wall("floor", {}, {0, 0, 1}, wm)});
  Gravity gravity({0, 0, -g});
  ParticleData& p = sys.particles;
  auto forces = [&] {
    p.zero_forces();
    ForceTally t;
    walls.compute(sys, NeighborList{}, {}, t);
    gravity.compute(sys, NeighborList{}, {}, t);
  };
  forces();
  for (int step = 0; step < 4000; ++step) {
    p.v[0] += p.f[0] * (0.5 * dt / m);
    p.x[0] += p.v[0] * dt;
    sys.time += dt;
    forces();
    p.v[0] += p.f[0] * (0.5 * dt / m);
  }
  const double delta = r - p.x[0].z;
  EXPECT_NEAR(delta, m * g / kn, 1e-8 * m * g / kn);
  EXPECT_NEAR(walls.wall_forces()[0].z, -m * g, 1e-8 * m * g);
  EXPECT_NEAR(p.v[0].z, 0.0, 1e-10);
}

TEST(Walls, MovingWallPositionAndRelativeVelocity) {
  WallSpec w = wall("piston", {0, 0, 1}, {0, 0, 1}, material(1e7, 0.3, 0.5));
  w.velocity = {0.2, 0.0, 0.1};
  w.start_time = 2.0;
  const GranularMaterial pm = material(1e7, 0.3, 0.5, 10.0);
  const ContactSettings s = hooke(1e3, TangentialModel::linear);
  Walls walls(s, {pm}, {}, {w});
  EXPECT_EQ(walls.wall_point(0, 0.0), (Vec3{0, 0, 1}));
  EXPECT_EQ(walls.wall_point(0, 2.0), (Vec3{0, 0, 1}));
  const Vec3 at3 = walls.wall_point(0, 3.5);
  EXPECT_DOUBLE_EQ(at3.x, 0.3);
  EXPECT_DOUBLE_EQ(at3.y, 0.0);
  EXPECT_DOUBLE_EQ(at3.z, 1.15);
  EXPECT_EQ(walls.wall_velocity(0, 1.9), Vec3{});
  EXPECT_EQ(walls.wall_velocity(0, 2.5), w.velocity);

  // A sphere at rest, overlapping the wall where it is at t = 3.5: the contact sees the wall
  // approaching (v_n = -0.1) and sliding under it (v_t = -0.2 x).
  const double r = 0.01, m = 1e-3, dt = 1e-4;
  System sys = bounded_system({-5, -5, -5}, {5, 5, 5}, dt);
  sys.particles.add({0.3, 0.0, 1.15 + r - 1e-3}, {}, m, r, 0, 0);
  sys.time = 3.5;
  compute(walls, sys);
  const Expected moving = expected_contact(s, pm, w.material, sys.particles.x[0], {}, {}, r, m, at3,
                                           {0, 0, 1}, w.velocity, dt);
  expect_vec_near(sys.particles.f[0], moving.force, 1e-12 * norm(moving.force), "moving");
  // Damping pushes harder than the spring alone, friction drags the sphere along +x.
  EXPECT_GT(sys.particles.f[0].z, 1e3 * 1e-3 * 1.01);
  EXPECT_GT(sys.particles.f[0].x, 0.0);
}

TEST(Walls, WallMovingIntoRestingSphereLaunchesIt) {
  // A wall moving at u hits a free sphere at rest: it leaves at (1 + e) u, as off an
  // infinitely heavy body (in the wall's frame the sphere comes in at u and leaves at e u).
  const double e = 0.5, u = 0.3, m = 1e-3, r = 0.01, kn = 1e4;
  const GranularMaterial mat = material(1e7, 0.3, e);
  WallSpec w = wall("pusher", {0, 0, 0}, {0, 0, 1}, mat);
  w.velocity = {0, 0, u};
  const double t_c = hooke_contact_time(kn, m, combine_materials(mat, mat).zeta);
  const double dt = t_c / 5000;
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, dt);
  sys.particles.add({0, 0, r + 5 * u * dt}, {}, m, r, 0, 0);
  Walls walls(hooke(kn), {mat}, {}, {w});
  ParticleData& p = sys.particles;
  compute(walls, sys);
  bool touched = false;
  for (int step = 0; step < 1000000; ++step) {
    p.v[0] += p.f[0] * (0.5 * dt / m);
    p.x[0] += p.v[0] * dt;
    sys.time += dt;
    sys.step += 1;
    compute(walls, sys);
    p.v[0] += p.f[0] * (0.5 * dt / m);
    if (walls.contact_counts()[0] > 0)
      touched = true;
    else if (touched)
      break;
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(p.v[0].z, (1 + e) * u, 1e-3 * u);
}

namespace {

/// Three spheres pressed into the floor (one also into a side wall), each sliding slowly so
/// the tangential springs load up but stick (mu = 10).
struct StickingSetup {
  ContactSettings settings = hooke(1e3, TangentialModel::linear);
  GranularMaterial mat = material(1e7, 0.3, 0.6, 10.0);
  std::vector<WallSpec> ws = {wall("floor", {0, 0, 0}, {0, 0, 1}, mat),
                              wall("side", {0, 0, 0}, {1, 0, 0}, mat)};
  System sys = bounded_system({0, 0, 0}, {1, 1, 1}, 1e-3);
  StickingSetup() {
    sys.particles.add({0.3, 0.5, 0.0095}, {0.01, 0.002, 0}, 1e-3, 0.01, 0, 10);
    sys.particles.add({0.0098, 0.2, 0.0097}, {0.0, 0.003, 0}, 1e-3, 0.01, 0, 11);
    sys.particles.add({0.6, 0.6, 0.0096}, {-0.004, 0.0, 0}, 1e-3, 0.01, 0, 12);
    sys.particles.add({0.6, 0.8, 0.5}, {0.0, 0.0, 0}, 1e-3, 0.01, 0, 13);  // touches nothing
    for (std::size_t i = 0; i < 4; ++i) sys.particles.omega[i] = {0.1 * i, -0.2, 0.05};
  }
  Walls make() const { return Walls(settings, {mat}, {}, ws); }
};

/// One step: forces at the current positions, then a drift (positions move tangentially).
void step(Walls& walls, System& sys) {
  compute(walls, sys);
  for (std::size_t i = 0; i < sys.particles.n_local(); ++i)
    sys.particles.x[i] += sys.particles.v[i] * sys.dt;
  sys.time += sys.dt;
  ++sys.step;
}

std::vector<Vec3> forces_by_tag(const System& sys, bool torque = false) {
  const ParticleData& p = sys.particles;
  std::vector<Vec3> out(p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i)
    out[static_cast<std::size_t>(p.tag[i] - 10)] = torque ? p.torque[i] : p.f[i];
  return out;
}

}  // namespace

TEST(Walls, TangentialHistorySurvivesSortingAndCheckpoints) {
  StickingSetup a, b;
  Walls wa = a.make(), wb = b.make();
  for (int k = 0; k < 3; ++k) {
    step(wa, a.sys);
    step(wb, b.sys);
  }
  // Reverse b's order: local indices change, tags stay.
  b.sys.particles.permute_local({3, 2, 1, 0});
  ASSERT_EQ(b.sys.particles.tag[0], 13);
  for (int k = 0; k < 2; ++k) {
    step(wa, a.sys);
    step(wb, b.sys);
    EXPECT_EQ(forces_by_tag(a.sys), forces_by_tag(b.sys)) << "after sorting, step " << k;
    EXPECT_EQ(forces_by_tag(a.sys, true), forces_by_tag(b.sys, true));
    for (std::size_t j = 0; j < 2; ++j)  // summed in another order (see below)
      expect_vec_near(wa.wall_forces()[j], wb.wall_forces()[j], 1e-15, "sorted wall force");
  }
  // The history matters: tag 10 sticks, so each step its spring grows by v_t dt, with
  // v_t = v + omega x arm = (0.01, 0.002, 0) + (0.2 * 0.00975, 0, 0) (arm = -(r - delta/2) z,
  // delta = 5e-4 stays fixed as it slides). The force of its sixth contact step is then
  // -k_t 5 v_t dt away from that of a fresh Walls (one step of history), and one more step
  // adds -k_t v_t dt.
  StickingSetup fresh_setup;
  fresh_setup.sys = a.sys;
  Walls fresh = fresh_setup.make();
  compute(fresh, fresh_setup.sys);
  const Vec3 before = forces_by_tag(a.sys)[0];
  compute(wa, a.sys);
  const Vec3 after = forces_by_tag(a.sys)[0];
  const Vec3 fresh_force = forces_by_tag(fresh_setup.sys)[0];
  const double kt_dt = a.settings.kt_over_kn * a.settings.kn * a.sys.dt;
  const Vec3 v_t{0.01 + 0.2 * 0.00975, 0.002, 0.0};
  expect_vec_near(after - before, v_t * -kt_dt, 1e-12, "one step of spring growth");
  expect_vec_near(after - fresh_force, v_t * (-5.0 * kt_dt), 1e-12, "history vs fresh");
  ASSERT_GT(norm(v_t * kt_dt), 1e-3);

  // Checkpoint: save a's walls and load them into a new Walls on a copy of the system (as a
  // resumed run has it: same array order): both continue bit-identically, wall forces too.
  ByteWriter w;
  wa.save_state(w);
  StickingSetup c, d;
  c.sys = a.sys;
  d.sys = a.sys;
  d.sys.particles.permute_local({2, 0, 3, 1});  // and one resumed in another order
  Walls wc = c.make(), wd = d.make();
  ByteReader rc(w.bytes()), rd(w.bytes());
  wc.load_state(rc);
  wd.load_state(rd);
  EXPECT_TRUE(rc.at_end());
  EXPECT_EQ(wc.wall_forces(), wa.wall_forces());
  EXPECT_EQ(wc.contact_counts(), wa.contact_counts());
  ASSERT_EQ(wc.contacts(c.sys).size(), 4u);
  EXPECT_EQ(wc.contacts(c.sys)[3].f_t, wa.contacts(a.sys)[3].f_t);
  for (int k = 0; k < 3; ++k) {
    step(wa, a.sys);
    step(wc, c.sys);
    step(wd, d.sys);
    EXPECT_EQ(forces_by_tag(a.sys), forces_by_tag(c.sys)) << "after loading, step " << k;
    EXPECT_EQ(forces_by_tag(a.sys, true), forces_by_tag(c.sys, true));
    EXPECT_EQ(wa.wall_forces(), wc.wall_forces());
    // Each particle's force is its own sum over the walls, in wall order: bit-identical in
    // any array order. A wall's force sums the particles in array order, so another order
    // may round differently in the last bit.
    EXPECT_EQ(forces_by_tag(a.sys), forces_by_tag(d.sys)) << "permuted, step " << k;
    EXPECT_EQ(forces_by_tag(a.sys, true), forces_by_tag(d.sys, true));
    for (std::size_t j = 0; j < 2; ++j)
      expect_vec_near(wa.wall_forces()[j], wd.wall_forces()[j], 1e-15, "permuted wall force");
  }
  ByteWriter w2, w3;
  wa.save_state(w2);
  wc.save_state(w3);
  EXPECT_EQ(w2.bytes(), w3.bytes());
}

TEST(Walls, HistoryResetsWhenTheContactOpens) {
  StickingSetup a;
  Walls wa = a.make();
  for (int k = 0; k < 4; ++k) step(wa, a.sys);
  const Vec3 x0 = a.sys.particles.x[0];
  a.sys.particles.x[0].z = 0.5;  // lift tag 10 off the floor
  compute(wa, a.sys);
  EXPECT_EQ(a.sys.particles.f[0], Vec3{});
  a.sys.particles.x[0] = x0;  // and put it back: it starts with a fresh spring
  compute(wa, a.sys);
  StickingSetup b;
  b.sys = a.sys;
  Walls fresh = b.make();
  compute(fresh, b.sys);
  EXPECT_EQ(a.sys.particles.f[0], b.sys.particles.f[0]);
  EXPECT_NE(a.sys.particles.f[1], b.sys.particles.f[1]);  // tag 11 kept its spring
}

TEST(Walls, CheckNamesOverlappingParticlesAndCrossingWalls) {
  const GranularMaterial mat = material(1e7, 0.3, 0.5);
  const ContactSettings s = hooke(1e3);
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, 1e-4);
  sys.particles.add({0.0, 0.0, 0.5}, {}, 1e-3, 0.01, 0, 3);
  sys.particles.add({0.2, 0.0, 0.0098}, {}, 1e-3, 0.01, 0, 7);  // overlaps by 2% of r
  const WallSpec floor = wall("floor", {0, 0, 0}, {0, 0, 1}, mat);
  {
    Walls walls(s, {mat}, {}, {floor});
    try {
      walls.check(sys);
      FAIL() << "an overlap of 2% of the radius was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("tag 7"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("floor"), std::string::npos) << e.what();
      EXPECT_EQ(e.where(), "wall.floor");
    }
    sys.particles.x[1].z = 0.00995;  // 0.5%: accepted
    EXPECT_NO_THROW(walls.check(sys));
    // Frozen particles are not checked.
    sys.particles.x[1].z = 0.005;
    EXPECT_THROW(walls.check(sys), Error);
    Walls frozen_ok(s, {mat}, {true}, {floor});
    EXPECT_NO_THROW(frozen_ok.check(sys));
    sys.particles.x[1].z = 0.1;
  }
  {
    Walls walls(s, {mat}, {}, {wall("roof", {0, 0, 0.3}, {0, 0, -1}, mat)});
    try {
      walls.check(sys);
      FAIL() << "a particle behind a wall was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("tag 3"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("wrong side"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("roof"), std::string::npos) << e.what();
    }
  }
  sys.particles.x[0].z = 0.1;
  {
    // Ceiling below the floor.
    Walls walls(s, {mat}, {}, {floor, wall("ceiling", {0, 0, -0.2}, {0, 0, -1}, mat)});
    try {
      walls.check(sys);
      FAIL() << "crossing walls were accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("cross"), std::string::npos) << what;
      EXPECT_NE(what.find("'floor'"), std::string::npos) << what;
      EXPECT_NE(what.find("'ceiling'"), std::string::npos) << what;
    }
  }
  {
    // A gap of 0.015 for particles of diameter 0.02.
    System thin = bounded_system({-1, -1, -1}, {1, 1, 1}, 1e-4);
    thin.particles.add({0, 0, 0.0075}, {}, 1e-3, 0.01, 0, 5);
    Walls walls(s, {mat}, {}, {floor, wall("lid", {0, 0, 0.015}, {0, 0, -1}, mat)});
    try {
      walls.check(thin);
      FAIL() << "walls closer than a particle diameter were accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'lid'"), std::string::npos) << what;
      EXPECT_NE(what.find("diameter"), std::string::npos) << what;
    }
  }
  {
    // Parallel but facing the same way (a wall behind a wall) is no gap problem.
    Walls walls(s, {mat}, {}, {floor, wall("subfloor", {0, 0, -0.5}, {0, 0, 1}, mat)});
    EXPECT_NO_THROW(walls.check(sys));
  }
  {
    // A lid moving down at 1 per unit time crosses the floor at t = 0.5: compute() stops.
    WallSpec lid = wall("lid", {0, 0, 0.5}, {0, 0, -1}, mat);
    lid.velocity = {0, 0, -1.0};
    Walls walls(s, {mat}, {}, {floor, lid});
    System empty = bounded_system({-1, -1, -1}, {1, 1, 1}, 0.1);
    empty.time = 0.4;
    empty.step = 4;
    EXPECT_NO_THROW(compute(walls, empty));
    empty.time = 0.6;
    empty.step = 6;
    try {
      compute(walls, empty);
      FAIL() << "walls that crossed during the run were accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), "step 6");
      EXPECT_NE(std::string(e.what()).find("'lid'"), std::string::npos) << e.what();
    }
  }
}

TEST(Walls, ConstructorRejectsBadInput) {
  const GranularMaterial mat = material(1e7, 0.3, 0.5);
  const ContactSettings s = hooke(1e3);
  try {
    Walls(s, {mat}, {}, {wall("bad", {0, 0, 0}, {0, 0, 0}, mat)});
    FAIL() << "a zero normal was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "wall.bad.normal");
  }
  try {
    Walls(s, {mat}, {}, {wall("soft", {0, 0, 0}, {0, 0, 1}, material(-1.0, 0.3, 0.5))});
    FAIL() << "a negative Young's modulus was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "wall.soft.young");
  }
  EXPECT_THROW(Walls(s, {mat}, {}, {wall("a", {}, {0, 0, 1}, mat), wall("a", {}, {1, 0, 0}, mat)}),
               Error);
  EXPECT_THROW(Walls(hooke(0.0), {mat}, {}, {}), Error);
  EXPECT_THROW(Walls(s, {mat}, {true, false}, {}), Error);
  // Normalised normals and default names.
  Walls ok(s, {mat}, {}, {wall("", {}, {0, 3, 4}, mat)});
  EXPECT_EQ(ok.specs()[0].name, "wall_0");
  EXPECT_DOUBLE_EQ(ok.specs()[0].normal.y, 0.6);
  EXPECT_DOUBLE_EQ(ok.specs()[0].normal.z, 0.8);
  EXPECT_EQ(ok.find_wall("wall_0"), 0);
  EXPECT_EQ(ok.find_wall("nope"), -1);
}

TEST(Walls, AreaOfAxisAlignedWalls) {
  const GranularMaterial mat = material(1e7, 0.3, 0.5);
  Walls walls(hooke(1e3), {mat}, {},
              {wall("z", {}, {0, 0, -2}, mat), wall("x", {}, {1, 0, 0}, mat),
               wall("tilted", {}, {1, 1, 0}, mat)});
  const Box box({0, 0, 0}, {2, 3, 4}, {true, true, false});
  EXPECT_DOUBLE_EQ(walls.wall_area(0, box), 6.0);
  EXPECT_DOUBLE_EQ(walls.wall_area(1, box), 12.0);
  EXPECT_THROW(walls.wall_area(2, box), Error);
}

TEST(Walls, FrozenSpeciesAndUnknownSpecies) {
  const GranularMaterial mat = material(1e7, 0.3, 0.5);
  System sys = bounded_system({-1, -1, -1}, {1, 1, 1}, 1e-4);
  sys.particles.add({0, 0, 0.005}, {}, 1e-3, 0.01, 1, 0);  // frozen species 1
  sys.particles.add({0.5, 0, 0.005}, {}, 1e-3, 0.01, 0, 1);
  Walls walls(hooke(1e3), {mat, mat}, {false, true}, {wall("floor", {}, {0, 0, 1}, mat)});
  compute(walls, sys);
  EXPECT_EQ(sys.particles.f[0], Vec3{});
  EXPECT_NEAR(sys.particles.f[1].z, 1e3 * 0.005, 1e-12);
  EXPECT_EQ(walls.contact_counts()[0], 1u);
  sys.particles.species[1] = 2;
  EXPECT_THROW(compute(walls, sys), Error);
}

#ifdef MESOPART_HAVE_OPENMP
TEST(Walls, IdenticalForOneAndTwoThreads) {
  // 20000 spheres in a unit box of six walls: several sum blocks, above kParallelMinimum.
  const GranularMaterial pm = material(1e6, 0.3, 0.7, 0.5), wm = material(1e7, 0.25, 0.6, 0.3);
  std::vector<WallSpec> ws = {
      wall("x_lo", {0, 0, 0}, {1, 0, 0}, wm), wall("x_hi", {1, 0, 0}, {-1, 0, 0}, wm),
      wall("y_lo", {0, 0, 0}, {0, 1, 0}, wm), wall("y_hi", {0, 1, 0}, {0, -1, 0}, wm),
      wall("z_lo", {0, 0, 0}, {0, 0, 1}, wm), wall("z_hi", {0, 0, 1}, {0, 0, -1}, wm)};
  ws[5].velocity = {0.01, 0.0, -0.05};
  auto make_system = [] {
    System sys = bounded_system({0, 0, 0}, {1, 1, 1}, 1e-5);
    CounterRng rng(5, StreamId::lattice_jitter, 0);
    for (std::int64_t i = 0; i < 20000; ++i) {
      const double r = 0.01 + 0.01 * rng.uniform();
      const Vec3 x{rng.uniform(), rng.uniform(), rng.uniform()};
      const Vec3 v{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
      sys.particles.add(x, v, 1e-3 * r / 0.01, r, 0, i);
      sys.particles.omega.back() = {10 * rng.uniform(), -5 * rng.uniform(), rng.uniform()};
    }
    return sys;
  };
  std::vector<Vec3> f[2], t[2], wf[2];
  double energy[2];
  std::size_t contacts = 0;
  const int saved = omp_get_max_threads();
  for (int threads = 0; threads < 2; ++threads) {
    omp_set_num_threads(threads + 1);
    System sys = make_system();
    Walls walls(ContactSettings{}, {pm}, {}, ws);
    for (int k = 0; k < 3; ++k) {
      step(walls, sys);
    }
    energy[threads] = compute(walls, sys, {true, false}).energy;
    f[threads] = sys.particles.f;
    t[threads] = sys.particles.torque;
    wf[threads] = walls.wall_forces();
    contacts = walls.contacts(sys).size();
  }
  omp_set_num_threads(saved);
  EXPECT_GT(contacts, 1000u);
  EXPECT_GT(energy[0], 0.0);
  EXPECT_EQ(f[0], f[1]);
  EXPECT_EQ(t[0], t[1]);
  EXPECT_EQ(wf[0], wf[1]);
  EXPECT_EQ(energy[0], energy[1]);
}
#endif
