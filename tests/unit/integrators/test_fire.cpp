#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/integrators/fire.hpp"

using namespace mesopart;

namespace {

// Harmonic repulsion U = sum_{i<j} k/2 (r_i + r_j - d_ij)^2 over overlapping pairs, all pairs,
// minimum image: the soft-sphere model whose minima below jamming have U = 0.
double harmonic_repulsion(System& s, double stiffness) {
  ParticleData& p = s.particles;
  for (std::size_t i = 0; i < p.n_local(); ++i) p.f[i] = {};
  double energy = 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::size_t j = i + 1; j < p.n_local(); ++j) {
      const Vec3 d = s.box.min_image(p.x[i] - p.x[j]);
      const double r = norm(d);
      const double overlap = p.radius[i] + p.radius[j] - r;
      if (overlap <= 0.0) continue;
      energy += 0.5 * stiffness * overlap * overlap;
      const Vec3 fij = (stiffness * overlap / r) * d;  // pushes i away from j
      p.f[i] += fij;
      p.f[j] -= fij;
    }
  return energy;
}

System random_spheres(std::size_t n, double phi, std::uint64_t seed) {
  System s;
  const double r = 0.5;
  const double volume = n * 4.0 / 3.0 * std::numbers::pi * r * r * r / phi;
  s.box = Box::cube(std::cbrt(volume));
  CounterRng rng(seed, StreamId::lattice_jitter, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u{rng.uniform(), rng.uniform(), rng.uniform()};
    s.particles.add(hadamard(u, s.box.lengths()), {}, i % 2 ? 1.0 : 3.0, r, 0,
                    static_cast<std::int64_t>(i));
  }
  return s;
}

}  // namespace

TEST(Fire, RemovesOverlapsOfRandomSoftSpheres) {
  System s = random_spheres(100, 0.45, 3);
  auto forces = [](System& sys) { return harmonic_repulsion(sys, 100.0); };
  const double e0 = forces(s);
  ASSERT_GT(e0, 1.0);  // the random start overlaps a lot
  FireOptions opt;
  opt.dt0 = 0.01;
  opt.force_tolerance = 1e-8;
  opt.max_step_length = 0.05;
  const FireResult res = minimize_fire(s, forces, opt);
  EXPECT_TRUE(res.converged) << res.steps << " steps, max force " << res.max_force;
  EXPECT_LT(res.max_force, 1e-8);
  EXPECT_LT(res.energy, 1e-14);
  // FIRE's velocity steering is what makes it fast: this start takes 93 steps; without the
  // mixing step 245, mixing with the wrong sign 123.
  EXPECT_LT(res.steps, 110u);
  EXPECT_GT(res.steps, 10u);
  // The reported energy is that of the final positions, and nothing overlaps any more.
  EXPECT_DOUBLE_EQ(forces(s), res.energy);
  for (const Vec3& v : s.particles.v) EXPECT_EQ(v, Vec3{});
}

TEST(Fire, FindsTheMinimumOfAQuadraticBowl) {
  System s;
  s.box = Box::cube(100.0);
  const std::vector<Vec3> centre{{10, 20, 30}, {-5, 3, 7}, {40, 41, 42}};
  const Vec3 stiffness{1.0, 4.0, 25.0};  // anisotropic: condition number 25
  for (int i = 0; i < 3; ++i) s.particles.add({0, 0, 0}, {}, 1.0 + i, 0.5, 0, i);
  auto bowl = [&](System& sys) {
    double e = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const Vec3 d = sys.particles.x[i] - centre[i];
      sys.particles.f[i] = -hadamard(stiffness, d);
      e += 0.5 * dot(hadamard(stiffness, d), d);
    }
    return e;
  };
  FireOptions opt;
  opt.dt0 = 0.02;
  opt.force_tolerance = 1e-9;
  opt.max_step_length = 1.0;
  const FireResult res = minimize_fire(s, bowl, opt);
  ASSERT_TRUE(res.converged);
  EXPECT_LT(res.steps, 420u);  // 358 steps; 543 without the velocity mixing
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(s.particles.x[i][d], centre[i][d], 1e-9 / stiffness[d]);
  EXPECT_LT(res.energy, 1e-17);
}

TEST(Fire, StepLengthCapAndStepLimit) {
  System s;
  s.box = Box::cube(1000.0);
  s.particles.add({0, 0, 0}, {}, 1.0, 0.5, 0, 0);
  // A constant pull with a distant minimum: |f| = 1 until x > 100.
  std::vector<Vec3> visited;
  auto pull = [&](System& sys) {
    const double x = sys.particles.x[0].x;
    visited.push_back(sys.particles.x[0]);
    sys.particles.f[0] = {x < 100.0 ? 1.0 : 100.0 - x, 0, 0};
    return x < 100.0 ? -x : 0.5 * (x - 100.0) * (x - 100.0) - 100.0;
  };
  FireOptions opt;
  opt.dt0 = 0.5;
  opt.max_step_length = 0.25;
  opt.max_steps = 50;
  const FireResult res = minimize_fire(s, pull, opt);
  EXPECT_FALSE(res.converged);
  EXPECT_EQ(res.steps, 50u);
  ASSERT_EQ(visited.size(), 51u);  // the first evaluation plus one per step
  double longest = 0.0;
  for (std::size_t k = 1; k < visited.size(); ++k)
    longest = std::max(longest, norm(visited[k] - visited[k - 1]));
  EXPECT_LE(longest, 0.25 + 1e-12);
  EXPECT_GT(longest, 0.2499);  // the cap was reached
}

TEST(Fire, AlreadyConvergedTakesNoStepAndBadInputThrows) {
  System s;
  s.particles.add({0.5, 0.5, 0.5}, {1, 2, 3}, 1.0, 0.5, 0, 0);
  auto flat = [](System& sys) {
    sys.particles.f[0] = {};
    return 0.0;
  };
  FireOptions opt;
  const FireResult res = minimize_fire(s, flat, opt);
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(res.steps, 0u);
  EXPECT_EQ(s.particles.v[0], Vec3{});
  opt.dt0 = -1.0;
  EXPECT_THROW(minimize_fire(s, flat, opt), Error);
  auto nan_force = [](System& sys) {
    sys.particles.f[0] = {std::nan(""), 0, 0};
    return 0.0;
  };
  EXPECT_THROW(minimize_fire(s, nan_force, FireOptions{}), Error);
}
