// Hard-sphere event-driven MD: two-sphere collisions (contact time against bisection on the
// ballistic distance, conservation, the textbook velocity rules), the cell list with cell
// crossings against an independent O(N^2) all-pairs oracle (same first 1000 collision times),
// a short dense-fluid run, Lubachevsky-Stillinger compression, System interop, and bad input.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/events/hard_sphere_md.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"

using namespace mesopart;

namespace {

System two_spheres(double length, Vec3 x1, Vec3 v1, double m1, double r1, Vec3 x2, Vec3 v2,
                   double m2, double r2) {
  System s;
  s.box = Box::cube(length);
  s.particles.add(x1, v1, m1, r1, 0, 10);
  s.particles.add(x2, v2, m2, r2, 0, 20);
  return s;
}

/// n spheres (a binary mixture when small_radius != 0.5: half of them small, with mass
/// proportional to volume) inserted at random at packing fraction phi, Maxwell-Boltzmann at kT=1.
System random_fluid(std::size_t n, double phi, std::uint64_t seed, double small_radius = 0.5) {
  System s;
  s.species.add({"A", 1.0, 0.5});
  const bool binary = small_radius != 0.5;
  const RadiusDistribution radii = binary ? RadiusDistribution::bidisperse(small_radius, 0.5, 0.5)
                                          : RadiusDistribution::mono(0.5);
  s.box = Box::cube(box_length_for_packing_fraction(n, radii.mean_radius_cubed(), phi));
  insert_random(
      s, n, radii, 0,
      binary ? ParticleMass::from_density(6.0 / std::numbers::pi) : ParticleMass::fixed(1.0), seed);
  assign_maxwell_boltzmann(s.particles, 1.0, seed, 3);
  return s;
}

TEST(HardSphereMD, HeadOnEqualMassesSwapVelocitiesAtThePredictedTime) {
  // Gap 1 closed at relative speed 2.5: contact at t = 0.4.
  HardSphereMD md(
      two_spheres(10.0, {4, 5, 5}, {1.5, 0, 0}, 1.0, 0.5, {6, 5, 5}, {-1, 0, 0}, 1.0, 0.5));
  std::vector<CollisionRecord> log;
  md.set_collision_observer([&](const CollisionRecord& c) { log.push_back(c); });
  md.run_until(1.0);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NEAR(log[0].time, 0.4, 1e-14);
  System out = two_spheres(10.0, {}, {}, 1, 0.5, {}, {}, 1, 0.5);
  md.write_to(out);
  EXPECT_NEAR(out.particles.v[0].x, -1.0, 1e-14);
  EXPECT_NEAR(out.particles.v[1].x, 1.5, 1e-14);
  // Positions at t = 1: contact points 4.6 / 5.6 then 0.6 more at the swapped speeds.
  EXPECT_NEAR(out.particles.x[0].x, 4.6 - 0.6, 1e-13);
  EXPECT_NEAR(out.particles.x[1].x, 5.6 + 0.6 * 1.5, 1e-13);
  // Impulse on tag 10 is -2.5 along x; virial r_ij . dp_i = (-1)(-2.5) = 2.5 > 0 (repulsion).
  EXPECT_NEAR(log[0].impulse_on_a.x, -2.5, 1e-14);
  EXPECT_NEAR(md.collision_virial_sum(), 2.5, 1e-13);
}

TEST(HardSphereMD, HeadOnUnequalMassesFollowTheTextbookFormula) {
  const double m1 = 1.0, m2 = 3.0, u1 = 2.0, u2 = -0.5;
  HardSphereMD md(
      two_spheres(10.0, {3, 5, 5}, {u1, 0, 0}, m1, 0.4, {6, 5, 5}, {u2, 0, 0}, m2, 0.7));
  md.run_until(3.0);
  System out = two_spheres(10.0, {}, {}, m1, 0.4, {}, {}, m2, 0.7);
  md.write_to(out);
  EXPECT_NEAR(out.particles.v[0].x, ((m1 - m2) * u1 + 2 * m2 * u2) / (m1 + m2), 1e-14);
  EXPECT_NEAR(out.particles.v[1].x, ((m2 - m1) * u2 + 2 * m1 * u1) / (m1 + m2), 1e-14);
  EXPECT_EQ(md.total_collisions(), 1u);
}

// Contact by fine ballistic stepping: march |d + v t| - sigma in steps of 1e-4 until it turns
// negative, then bisect that step. Independent of the quadratic the engine solves.
double stepped_contact(Vec3 d, Vec3 v, double sigma, double t_max) {
  auto gap = [&](double t) { return norm(d + t * v) - sigma; };
  constexpr double step = 1e-4;
  double lo = 0.0;
  while (lo < t_max && gap(lo + step) > 0) lo += step;
  double hi = lo + step;
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (gap(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(HardSphereMD, OffCentreCollisionsMatchBisectionAndConserveEnergyAndMomentum) {
  CounterRng rng(3, StreamId::initial_velocities, 0);
  int collided = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const double m1 = 0.5 + rng.uniform(), m2 = 0.5 + 2 * rng.uniform();
    const double r1 = 0.3 + 0.3 * rng.uniform(), r2 = 0.3 + 0.3 * rng.uniform();
    const Vec3 x1{3, 5, 5};
    const Vec3 x2{7, 5 + 0.8 * (rng.uniform() - 0.5), 5 + 0.8 * (rng.uniform() - 0.5)};
    const Vec3 v1{1 + rng.uniform(), 0.3 * rng.normal(), 0.3 * rng.normal()};
    const Vec3 v2{-rng.uniform(), 0.3 * rng.normal(), 0.3 * rng.normal()};
    const System start = two_spheres(12.0, x1, v1, m1, r1, x2, v2, m2, r2);
    HardSphereMD md(start);
    std::vector<CollisionRecord> log;
    md.set_collision_observer([&](const CollisionRecord& c) { log.push_back(c); });
    const double e0 = md.kinetic_energy();
    const Vec3 p0 = md.momentum();
    md.run_until(5.0);
    if (log.empty()) continue;
    ++collided;
    const double t_bisect = stepped_contact(x1 - x2, v1 - v2, r1 + r2, 5.0);
    EXPECT_NEAR(log[0].time, t_bisect, 1e-12) << "trial " << trial;
    EXPECT_NEAR(md.kinetic_energy(), e0, 1e-14 * e0);
    EXPECT_NEAR(norm(md.momentum() - p0), 0.0, 1e-14 * (norm(p0) + 1));
    // The contact vector has length sigma.
    EXPECT_NEAR(norm(log[0].contact), r1 + r2, 1e-12);
    // Textbook: v1' = v1 - 2 m2/(m1+m2) ((v1-v2).n) n.
    const Vec3 n = log[0].contact / norm(log[0].contact);
    const Vec3 expected_v1 = v1 - (2 * m2 / (m1 + m2) * dot(v1 - v2, n)) * n;
    System out = start;
    md.write_to(out);
    EXPECT_NEAR(norm(out.particles.v[0] - expected_v1), 0.0, 1e-14);
  }
  EXPECT_GT(collided, 25);
}

TEST(HardSphereMD, FreeFlightCrossesPeriodicFacesAndKeepsUnwrappedPositions) {
  // Equal velocities: the pair never meets, both cross the faces ~ 8 times per axis.
  const Vec3 x1{1, 1, 1}, x2{5, 5, 5}, v{3.1, -2.3, 0.7};
  HardSphereMD md(two_spheres(8.0, x1, v, 1, 0.5, x2, v, 1, 0.5));
  md.run_until(20.0);
  const auto u = md.unwrapped_positions();
  EXPECT_NEAR(norm(u[0] - (x1 + 20.0 * v)), 0.0, 1e-12);
  EXPECT_NEAR(norm(u[1] - (x2 + 20.0 * v)), 0.0, 1e-12);
  EXPECT_EQ(md.total_collisions(), 0u);
  EXPECT_GT(md.cell_crossings(), 100u);
  System out = two_spheres(8.0, x1, v, 1, 0.5, x2, v, 1, 0.5);
  md.write_to(out);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(out.box.contains(out.particles.x[k]));
    EXPECT_NEAR(norm(out.box.unwrap(out.particles.x[k], out.particles.image[k]) - u[k]), 0.0,
                1e-12);
  }
  EXPECT_EQ(out.particles.image[0][0], static_cast<int>(std::floor((1 + 20 * 3.1) / 8.0)));
  EXPECT_EQ(out.particles.image[0][1], static_cast<int>(std::floor((1 - 20 * 2.3) / 8.0)));
}

// ---- the O(N^2) oracle: everyone synchronised at every collision, every pair predicted over
// the 27 images around the nearest one, the earliest taken by a full scan. Written without the
// engine's code (its own quadratic, its own collision rule).
class AllPairsOracle {
 public:
  explicit AllPairsOracle(const System& s)
      : box_(s.box),
        x_(s.particles.x),
        v_(s.particles.v),
        m_(s.particles.mass),
        r_(s.particles.radius),
        n_(x_.size()),
        next_(n_ * n_, kNever) {
    for (std::size_t i = 0; i < n_; ++i) predict_row(i);
  }
  double next_collision() {
    std::size_t bi = 0, bj = 0;
    double best = kNever;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = i + 1; j < n_; ++j)
        if (next_[i * n_ + j] < best) best = next_[i * n_ + j], bi = i, bj = j;
    for (std::size_t k = 0; k < n_; ++k) x_[k] += (best - t_) * v_[k];
    t_ = best;
    const Vec3 d = box_.min_image(x_[bi] - x_[bj]);
    const Vec3 n = d / norm(d);
    const double vn = dot(v_[bi] - v_[bj], n);
    v_[bi] -= (2 * m_[bj] / (m_[bi] + m_[bj]) * vn) * n;
    v_[bj] += (2 * m_[bi] / (m_[bi] + m_[bj]) * vn) * n;
    predict_row(bi);
    predict_row(bj);
    return t_;
  }

 private:
  static constexpr double kNever = 1e300;
  void predict_row(std::size_t i) {
    for (std::size_t j = 0; j < n_; ++j) {
      if (j == i) continue;
      const Vec3 d0 = box_.min_image(x_[i] - x_[j]);
      const Vec3 v = v_[i] - v_[j];
      const double sigma = r_[i] + r_[j];
      double best = kNever;
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const Vec3 d = d0 + Vec3{a * box_.length(0), b * box_.length(1), c * box_.length(2)};
            const double bb = dot(d, v);
            if (bb >= 0) continue;
            const double disc = bb * bb - norm2(v) * (norm2(d) - sigma * sigma);
            if (disc < 0) continue;
            best = std::min(best, (-bb - std::sqrt(disc)) / norm2(v));
          }
      next_[std::min(i, j) * n_ + std::max(i, j)] = best < kNever ? t_ + best : kNever;
    }
  }
  Box box_;
  std::vector<Vec3> x_, v_;
  std::vector<double> m_, r_;
  std::size_t n_;
  std::vector<double> next_;
  double t_ = 0.0;
};

std::vector<double> engine_collision_times(const System& s, int max_cells, int count) {
  HardSphereOptions options;
  options.max_cells_per_axis = max_cells;
  HardSphereMD md(s, options);
  std::vector<double> times;
  md.set_collision_observer([&](const CollisionRecord& c) { times.push_back(c.time); });
  md.run_collisions(static_cast<std::uint64_t>(count));
  return times;
}

TEST(HardSphereMD, CellListGivesTheSameCollisionSequenceAsTheAllPairsOracle) {
  // Binary mixture (radii 0.35 / 0.5, mass ~ volume), phi = 0.3: 6 cells per axis.
  const System s = random_fluid(200, 0.3, 17, 0.35);
  constexpr int kCollisions = 1000;
  AllPairsOracle oracle(s);
  std::vector<double> expected(kCollisions);
  for (auto& t : expected) t = oracle.next_collision();
  for (const int max_cells : {0, 2, 1}) {  // the full grid, and the coarse-grid fallbacks
    HardSphereOptions options;
    options.max_cells_per_axis = max_cells;
    EXPECT_EQ(HardSphereMD(s, options).cells_per_axis()[0], max_cells == 0 ? 6 : max_cells);
    const auto times = engine_collision_times(s, max_cells, kCollisions);
    ASSERT_EQ(times.size(), expected.size());
    double worst = 0;
    for (int k = 0; k < kCollisions; ++k) {
      worst = std::max(worst, std::abs(times[k] - expected[k]));
      ASSERT_NEAR(times[k], expected[k], 1e-10) << "collision " << k << ", cells " << max_cells;
    }
    fmt::print("max_cells {}: first {} collision times agree with the oracle to {:.1e}\n",
               max_cells, kCollisions, worst);
  }
}

TEST(HardSphereMD, DenseFluidConservesEnergyAndMomentumWithoutOverlaps) {
  HardSphereMD md(random_fluid(500, 0.3, 23));
  md.compress({.target_packing_fraction = 0.45, .kT = 1.0, .diameter_growth_rate = 0.2});
  const double e0 = md.kinetic_energy();
  md.run_collisions(200000);
  md.check_no_overlaps();
  EXPECT_NEAR(md.kinetic_energy(), e0, 1e-12 * e0);
  EXPECT_NEAR(norm(md.momentum()), 0.0, 1e-11);
  EXPECT_NEAR(md.packing_fraction(), 0.45, 1e-14);
  EXPECT_EQ(md.collisions(), 200000u);
}

TEST(HardSphereMD, LubachevskyStillingerCompressesWithoutOverlapsToTheExactTarget) {
  const System s = random_fluid(500, 0.05, 29);
  HardSphereMD md(s);
  const CompressionResult result =
      md.compress({.target_packing_fraction = 0.50, .kT = 1.0, .diameter_growth_rate = 0.1});
  EXPECT_NEAR(result.packing_fraction, 0.50, 1e-14);
  EXPECT_NEAR(md.packing_fraction(), 0.50, 1e-14);
  EXPECT_GT(result.collisions, 1000u);
  md.check_no_overlaps();
  EXPECT_NEAR(md.temperature(), 1.0, 1e-12);
  // Every radius was scaled by the same factor (10^(1/3)).
  EXPECT_NEAR(md.radius(0) / s.particles.radius[0], std::cbrt(10.0), 1e-13);
  md.run_collisions(20000);
  md.check_no_overlaps();
  fmt::print("LS 0.05 -> 0.50: {} collisions in t = {:.3f}\n", result.collisions, result.duration);
}

TEST(HardSphereMD, LubachevskyStillingerCompressesABinaryMixture) {
  HardSphereMD md(random_fluid(400, 0.1, 31, 0.3));
  md.compress({.target_packing_fraction = 0.55, .kT = 1.0, .diameter_growth_rate = 0.05});
  EXPECT_NEAR(md.packing_fraction(), 0.55, 1e-14);
  md.run_collisions(20000);
  md.check_no_overlaps();
}

TEST(HardSphereMD, WritesBackIntoTheSystemForWritersAndAnalyses) {
  System s = random_fluid(100, 0.2, 37);
  HardSphereMD md(s);
  md.run_until(7.5);
  md.write_to(s);
  EXPECT_DOUBLE_EQ(s.time, 7.5);
  const auto u = md.unwrapped_positions();
  for (std::size_t i = 0; i < 100; ++i) {
    ASSERT_TRUE(s.box.contains(s.particles.x[i]));
    ASSERT_NEAR(norm(s.box.unwrap(s.particles.x[i], s.particles.image[i]) - u[i]), 0.0, 1e-10);
  }
  std::ostringstream out;
  write_extxyz_frame(out, s);
  EXPECT_NE(out.str().find("Time=7.5"), std::string::npos);
  // A System written back can start a new engine (it holds no overlaps).
  HardSphereMD again(s);
  EXPECT_NEAR(again.kinetic_energy(), md.kinetic_energy(), 1e-12 * md.kinetic_energy());
}

TEST(HardSphereMD, KeepsItsCellOrderInsideAndTheSystemOrderOutside) {
  // The engine sorts its particles by cell; everything it hands out is in the System's order.
  // A binary mixture tells particles apart by radius and mass; a free flight (time 0.05, a
  // fraction of a collision time) is checked against x + v t for the spheres that did not
  // collide.
  System s = random_fluid(400, 0.3, 41, 0.3);
  const System start = s;
  HardSphereMD md(s);
  std::vector<bool> collided(400, false);
  std::vector<std::size_t> index_of_tag(1000, 0);
  for (std::size_t i = 0; i < 400; ++i)
    index_of_tag[static_cast<std::size_t>(s.particles.tag[i])] = i;
  md.set_collision_observer([&](const CollisionRecord& c) {
    collided[index_of_tag[static_cast<std::size_t>(c.tag_a)]] = true;
    collided[index_of_tag[static_cast<std::size_t>(c.tag_b)]] = true;
  });
  md.run_until(0.05);
  ASSERT_EQ(md.tags().size(), 400u);
  const auto u = md.unwrapped_positions();
  md.write_to(s);
  int free_flights = 0;
  for (std::size_t i = 0; i < 400; ++i) {
    EXPECT_EQ(md.tags()[i], start.particles.tag[i]);
    EXPECT_EQ(md.radius(i), start.particles.radius[i]);
    EXPECT_EQ(s.particles.mass[i], start.particles.mass[i]);
    if (collided[i]) continue;
    ++free_flights;
    EXPECT_EQ(s.particles.v[i], start.particles.v[i]);
    EXPECT_NEAR(norm(u[i] - (start.particles.x[i] + 0.05 * start.particles.v[i])), 0.0, 1e-12);
  }
  EXPECT_GT(free_flights, 50);
  EXPECT_LT(free_flights, 350);
}

// ---- bad input ----

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(HardSphereMD, RefusesOverlappingSpheresNamingTheTagsAndDistance) {
  const std::string what = error_of([] {
    HardSphereMD md(two_spheres(10, {5, 5, 5}, {}, 1, 0.5, {5.9, 5, 5}, {}, 1, 0.5));
  });
  EXPECT_NE(what.find("tags 10 and 20 overlap"), std::string::npos) << what;
  EXPECT_NE(what.find("distance 0.9"), std::string::npos) << what;
  // Touching is fine.
  EXPECT_NO_THROW(HardSphereMD(two_spheres(10, {5, 5, 5}, {}, 1, 0.5, {6, 5, 5}, {}, 1, 0.5)));
  // Overlap through the periodic boundary.
  const std::string wrapped = error_of([] {
    HardSphereMD md(two_spheres(10, {0.2, 5, 5}, {}, 1, 0.5, {9.5, 5, 5}, {}, 1, 0.5));
  });
  EXPECT_NE(wrapped.find("overlap"), std::string::npos) << wrapped;
}

TEST(HardSphereMD, RefusesPackingFractionsAboveThePhysicalMaximum) {
  // 30 unit spheres in a 3.1^3 box: phi = 0.526 is fine; 30 in 2.6^3: phi = 0.894 is not.
  System s;
  s.box = Box::cube(2.6);
  for (int k = 0; k < 30; ++k) s.particles.add({0.08 * k, 0.0, 0.0}, {}, 1, 0.5, 0, k);
  const std::string what = error_of([&] { HardSphereMD md(s); });
  EXPECT_NE(what.find("above the physical maximum 0.740480"), std::string::npos) << what;

  HardSphereMD md(random_fluid(200, 0.1, 41));
  const std::string target = error_of([&] { md.compress({.target_packing_fraction = 0.75}); });
  EXPECT_NE(target.find("above the physical maximum 0.7405"), std::string::npos) << target;
  const std::string below = error_of([&] { md.compress({.target_packing_fraction = 0.05}); });
  EXPECT_NE(below.find("not above the current"), std::string::npos) << below;
}

TEST(HardSphereMD, RefusesBoxesTooSmallForTheCellGridAndBoundedAxes) {
  // 3.5 long, diameter 2: shorter than twice the diameter.
  const std::string tiny = error_of([] {
    HardSphereMD md(two_spheres(3.5, {0.5, 0.5, 0.5}, {}, 1, 1.0, {2.5, 2, 2}, {}, 1, 0.3));
  });
  EXPECT_NE(tiny.find("shorter than twice the largest diameter"), std::string::npos) << tiny;
  // 5 long, diameter 2: 2 cells; refused only when asked to insist on 3.
  const System two_cells = two_spheres(5, {0.5, 0.5, 0.5}, {}, 1, 1.0, {3, 3, 3}, {}, 1, 0.3);
  EXPECT_NO_THROW(HardSphereMD{two_cells});
  HardSphereOptions strict;
  strict.allow_fewer_than_3_cells = false;
  const std::string coarse = error_of([&] { HardSphereMD md(two_cells, strict); });
  EXPECT_NE(coarse.find("only 2 cell(s)"), std::string::npos) << coarse;

  System bounded = two_spheres(10, {2, 2, 2}, {}, 1, 0.5, {6, 6, 6}, {}, 1, 0.5);
  bounded.box = Box({0, 0, 0}, {10, 10, 10}, {true, false, true});
  const std::string walls = error_of([&] { HardSphereMD md(bounded); });
  EXPECT_NE(walls.find("axis y is not periodic"), std::string::npos) << walls;

  System none;
  none.box = Box::cube(5);
  EXPECT_NE(error_of([&] { HardSphereMD md(none); }).find("no particles"), std::string::npos);
}

TEST(HardSphereMD, RefusesRunningBackwardsAndBadRadii) {
  HardSphereMD md(two_spheres(10, {2, 2, 2}, {1, 0, 0}, 1, 0.5, {6, 6, 6}, {}, 1, 0.5));
  md.run_until(1.0);
  EXPECT_NE(error_of([&] { md.run_until(0.5); }).find("lies before"), std::string::npos);
  const std::string radius = error_of([] {
    HardSphereMD bad(two_spheres(10, {2, 2, 2}, {}, 1, -0.5, {6, 6, 6}, {}, 1, 0.5));
  });
  EXPECT_NE(radius.find("tag 10"), std::string::npos) << radius;
}

}  // namespace
