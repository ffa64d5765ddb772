#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

#include "mesopart/core/random.hpp"
#include "mesopart/integrators/nve_sphere.hpp"

using namespace mesopart;

namespace {

// Forces from a callback, ignoring the neighbour list: enough for one or two spheres.
class CallbackForces final : public Interaction {
 public:
  explicit CallbackForces(std::function<void(System&)> forces) : forces_(std::move(forces)) {}
  std::string name() const override { return "test_callback"; }
  double cutoff(int, int) const override { return 0.0; }
  void compute(System& system, const NeighborList&, const ForceFlags&, ForceTally&) override {
    forces_(system);
  }

 private:
  std::function<void(System&)> forces_;
};

// Two spheres joined by a linear spring U = k/2 (|x_0 - x_1| - r0)^2 and a torsion spring
// U = kappa/2 (theta_0 - theta_1)^2 about z. The spheres carry no orientation, so the spring
// keeps the rotation angles itself and drifts them with the same half-step omega the
// integrator drifts x with (theta += dt omega after initial_integrate): that is the
// velocity-Verlet update of theta, so the whole system is symplectic and conserves energy.
class SpringPair final : public Interaction {
 public:
  SpringPair(double stiffness, double rest_length, double torsion)
      : stiffness_(stiffness), rest_length_(rest_length), torsion_(torsion) {}
  std::string name() const override { return "test_spring_pair"; }
  double cutoff(int, int) const override { return 0.0; }
  void drift_angles(const System& s) {
    for (int k = 0; k < 2; ++k) theta_[k] += s.dt * s.particles.omega[static_cast<size_t>(k)].z;
  }
  void compute(System& s, const NeighborList&, const ForceFlags&, ForceTally& tally) override {
    ParticleData& p = s.particles;
    const Vec3 d = p.x[0] - p.x[1];
    const double r = norm(d);
    const Vec3 f0 = (-stiffness_ * (r - rest_length_) / r) * d;
    p.f[0] += f0;
    p.f[1] -= f0;
    const double twist = theta_[0] - theta_[1];
    p.torque[0] += Vec3{0, 0, -torsion_ * twist};
    p.torque[1] -= Vec3{0, 0, -torsion_ * twist};
    tally.energy +=
        0.5 * stiffness_ * (r - rest_length_) * (r - rest_length_) + 0.5 * torsion_ * twist * twist;
  }

 private:
  double stiffness_, rest_length_, torsion_;
  double theta_[2] = {0.0, 0.0};
};

// The Simulation::run step order: forces once, then per step initial_integrate, clock,
// forces, final_integrate. `after_drift` runs between the drift and the force evaluation.
struct Driver {
  Driver(
      System& s, Integrator& i, Interaction& f, std::function<void()> drift_hook = [] {})
      : system(s), integrator(i), forces(f), after_drift(std::move(drift_hook)) {}
  System& system;
  Integrator& integrator;
  Interaction& forces;
  std::function<void()> after_drift;
  ForceTally tally;

  void compute() {
    system.particles.zero_forces();
    tally = {};
    forces.compute(system, NeighborList{}, ForceFlags{true, false}, tally);
  }
  void run(
      int steps, const std::function<void()>& each_step = [] {}) {
    for (int k = 0; k < steps; ++k) {
      integrator.initial_integrate(system);
      after_drift();
      ++system.step;
      system.time += system.dt;
      compute();
      integrator.final_integrate(system, tally);
      each_step();
    }
  }
};

System one_sphere(double mass, double radius, const Vec3& x0, const Vec3& v0) {
  System s;
  s.box = Box::cube(100.0);
  Species grain;
  grain.name = "grain";
  s.species.add(grain);
  s.particles.add(x0, v0, mass, radius, 0, 0);
  return s;
}

}  // namespace

TEST(NveSphere, ConstantTorqueSpinsUpLinearly) {
  const double mass = 2.5, radius = 0.3;
  const double inertia = 0.4 * mass * radius * radius;
  EXPECT_DOUBLE_EQ(sphere_moment_of_inertia(mass, radius), inertia);
  System s = one_sphere(mass, radius, {50, 50, 50}, {});
  s.dt = 0.01;
  const Vec3 torque{0.3, -1.2, 0.7};
  CallbackForces constant([&](System& sys) { sys.particles.torque[0] += torque; });
  NveSphere nve;
  EXPECT_EQ(nve.name(), "nve_sphere");
  Driver driver(s, nve, constant);
  driver.compute();
  driver.run(1000);
  const double t = 1000 * 0.01;
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(s.particles.omega[0][d], torque[d] * t / inertia, 1e-12 * t / inertia) << d;
  // A torque does not push the centre.
  EXPECT_EQ(s.particles.x[0], (Vec3{50, 50, 50}));
  EXPECT_EQ(s.particles.v[0], Vec3{});
}

TEST(NveSphere, ConstantForceGivesTheParabola) {
  const double mass = 1.7;
  const Vec3 x0{10, 20, 30}, v0{0.5, -0.25, 1.0}, force{-0.4, 0.9, -3.0};
  System s = one_sphere(mass, 0.5, x0, v0);
  s.dt = 0.003;
  CallbackForces constant([&](System& sys) { sys.particles.f[0] += force; });
  NveSphere nve;
  Driver driver(s, nve, constant);
  driver.compute();
  driver.run(2000);
  const double t = 2000 * 0.003;
  const Vec3 expected_x = x0 + v0 * t + force * (t * t / (2 * mass));
  const Vec3 expected_v = v0 + force * (t / mass);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(s.particles.x[0][d], expected_x[d], 1e-11) << d;
    EXPECT_NEAR(s.particles.v[0][d], expected_v[d], 1e-12) << d;
  }
  EXPECT_EQ(s.particles.omega[0], Vec3{});
}

TEST(NveSphere, PointParticleDoesNotRotate) {
  System s = one_sphere(1.0, 0.0, {1, 1, 1}, {});
  CallbackForces constant([](System& sys) { sys.particles.torque[0] += Vec3{1, 2, 3}; });
  NveSphere nve;
  Driver driver(s, nve, constant);
  driver.compute();
  driver.run(10);
  EXPECT_EQ(s.particles.omega[0], Vec3{});
}

namespace {

// Largest |E(t) - E(0)| of the spring pair over a fixed time, at time step dt.
double spring_pair_energy_error(double dt) {
  System s;
  s.box = Box::cube(100.0);
  Species grain;
  grain.name = "grain";
  s.species.add(grain);
  const double m0 = 1.0, m1 = 3.0, r0 = 0.4, r1 = 0.7;
  s.particles.add({50, 50, 50}, {0.1, 0.8, -0.2}, m0, r0, 0, 0);
  s.particles.add({51.3, 50.2, 49.9}, {-0.05, -0.3, 0.1}, m1, r1, 0, 1);
  s.particles.omega[0] = {0.3, -0.2, 2.0};
  s.particles.omega[1] = {-0.1, 0.4, -1.0};
  s.dt = dt;
  SpringPair spring(40.0, 1.0, 0.5);
  NveSphere nve;
  Driver driver(s, nve, spring, [&] { spring.drift_angles(s); });
  const double i0 = 0.4 * m0 * r0 * r0, i1 = 0.4 * m1 * r1 * r1;  // solid spheres, by hand
  auto energy = [&] {
    const ParticleData& p = s.particles;
    return driver.tally.energy + 0.5 * m0 * norm2(p.v[0]) + 0.5 * m1 * norm2(p.v[1]) +
           0.5 * i0 * norm2(p.omega[0]) + 0.5 * i1 * norm2(p.omega[1]);
  };
  driver.compute();
  const double e0 = energy();
  double worst = 0.0;
  driver.run(static_cast<int>(std::lround(4.0 / dt)),
             [&] { worst = std::max(worst, std::abs(energy() - e0)); });
  // The torsion must have done real work, or the rotational kicks went untested.
  EXPECT_GT(std::abs(s.particles.omega[0].z - 2.0), 0.5);
  return worst / e0;
}

}  // namespace

TEST(NveSphere, SpringPairConservesEnergyToSecondOrder) {
  const double coarse = spring_pair_energy_error(0.01);
  const double fine = spring_pair_energy_error(0.005);
  EXPECT_LT(coarse, 5e-3);
  EXPECT_GT(coarse, 1e-7);  // not zero: the ratio below is meaningful
  EXPECT_NEAR(coarse / fine, 4.0, 0.4) << coarse << " " << fine;
}

TEST(NveSphere, FrozenSpheresIgnoreForcesAndMoveAtTheirPrescribedVelocity) {
  System s;
  s.box = Box::cube(100.0);
  Species substrate;
  substrate.name = "substrate";
  substrate.frozen = true;
  substrate.move_velocity = {0.0, 0.0, -2.0};
  substrate.move_start = 0.5;
  s.species.add(substrate);
  Species grain;
  grain.name = "grain";
  s.species.add(grain);
  const Vec3 frozen_x0{10, 10, 10};
  s.particles.add(frozen_x0, {3, 3, 3}, 1.0, 0.5, 0, 0);  // a stray initial velocity
  s.particles.add({20, 20, 20}, {}, 1.0, 0.5, 1, 1);
  s.particles.omega[0] = {1, 1, 1};
  s.dt = 0.125;  // exact in binary: the clock hits move_start = 0.5 exactly
  // The same force and torque on both; record the frozen sphere's velocity as forces see it.
  std::vector<Vec3> seen_velocity;
  CallbackForces push([&](System& sys) {
    for (std::size_t i = 0; i < 2; ++i) {
      sys.particles.f[i] += Vec3{5, 0, 1};
      sys.particles.torque[i] += Vec3{0, 2, 0};
    }
    seen_velocity.push_back(sys.particles.v[0]);
  });
  NveSphere nve;
  Driver driver(s, nve, push);
  driver.compute();
  seen_velocity.clear();
  // Steps starting at t = 0, 0.125, 0.25, 0.375: before move_start, the sphere stays put.
  driver.run(4, [&] {
    EXPECT_EQ(s.particles.x[0], frozen_x0);
    EXPECT_EQ(s.particles.v[0], Vec3{});
    EXPECT_EQ(s.particles.omega[0], Vec3{});
  });
  ASSERT_EQ(seen_velocity.size(), 4u);
  for (const Vec3& v : seen_velocity) EXPECT_EQ(v, Vec3{});
  // From the step starting at t = move_start on it moves at move_velocity, force or not.
  seen_velocity.clear();
  driver.run(4);
  ASSERT_EQ(seen_velocity.size(), 4u);
  for (const Vec3& v : seen_velocity) EXPECT_EQ(v, (Vec3{0, 0, -2}));
  EXPECT_EQ(s.particles.v[0], (Vec3{0, 0, -2}));
  EXPECT_EQ(s.particles.x[0], (Vec3{10, 10, 10 - 2.0 * 0.5}));
  EXPECT_EQ(s.particles.omega[0], Vec3{});
  // The free sphere felt the same force: it moved and spun.
  EXPECT_NEAR(s.particles.x[1].x, 20 + 0.5 * 5 * 1.0 * 1.0, 1e-12);
  EXPECT_NEAR(s.particles.omega[1].y, 2 * 1.0 / (0.4 * 1.0 * 0.5 * 0.5), 1e-12);
}

TEST(NveSphere, BitIdenticalForOneAndTwoThreads) {
  // Enough spheres for the parallel loops to engage (kParallelMinimum).
  auto run = [](int threads) {
#ifdef MESOPART_HAVE_OPENMP
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    System s;
    s.box = Box::cube(100.0);
    Species grain;
    grain.name = "grain";
    s.species.add(grain);
    Species wall;
    wall.name = "wall";
    wall.frozen = true;
    wall.move_velocity = {0.1, 0, 0};
    s.species.add(wall);
    CounterRng rng(5, StreamId::lattice_jitter, 0);
    for (int i = 0; i < 5000; ++i)
      s.particles.add({100 * rng.uniform(), 100 * rng.uniform(), 100 * rng.uniform()},
                      {rng.normal(), rng.normal(), rng.normal()}, 1.0 + rng.uniform(),
                      0.2 + 0.5 * rng.uniform(), i % 7 == 0 ? 1 : 0, i);
    // A position-dependent force and torque, so any change in the order of updates shows.
    CallbackForces field([](System& sys) {
      ParticleData& p = sys.particles;
      for (std::size_t i = 0; i < p.n_local(); ++i) {
        p.f[i] += Vec3{std::sin(p.x[i].y), std::cos(p.x[i].z), -std::sin(p.x[i].x)};
        p.torque[i] += Vec3{std::cos(p.x[i].x), 0.3, std::sin(p.x[i].z)} * 0.01;
      }
    });
    s.dt = 0.01;
    NveSphere nve;
    Driver driver(s, nve, field);
    driver.compute();
    driver.run(20);
    return s.particles;
  };
  const ParticleData one = run(1), two = run(2);
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.v, two.v);
  EXPECT_EQ(one.omega, two.omega);
}
