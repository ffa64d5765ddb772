// Hard-cube event-driven MD: two-cube collisions (the textbook head-on swap, the contact time
// against predict_collision on the raw flights, energy and momenta conserved through spinning
// collisions), the cell grid against the one-cell all-pairs mode, iteration-capped re-checks, a
// melting fluid (no overlaps, conservation, equipartition, cubatic order lost), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/events/hard_polyhedron_md.hpp"

using namespace mesopart;

namespace {

Quat random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  return normalised(Quat{gauss(rng), gauss(rng), gauss(rng), gauss(rng)});
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  const Vec3 g{gauss(rng), gauss(rng), gauss(rng)};
  return g / norm(g);
}

HardPolyhedronStart two_bodies(const FreeFlight& a, const FreeFlight& b) {
  return {{a.position, b.position},
          {a.orientation, b.orientation},
          {a.velocity, b.velocity},
          {a.angular_velocity, b.angular_velocity}};
}

/// Relative difference of two vectors, against `scale`.
double vector_error(const Vec3& x, const Vec3& y, double scale) {
  return norm(x - y) / scale;
}

}  // namespace

TEST(HardPolyhedronMD, HeadOnFaceCollisionSwapsVelocitiesAtTheGapOverClosingSpeed) {
  // Aligned unit cubes, faces 1 apart, closing at 2: contact at t = 0.5.
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  HardPolyhedronMD md(cube, 1.0, Box::cube(12.0),
                      two_bodies({{4, 6, 6}, {1, 0, 0}, Quat::identity(), {}},
                                 {{6, 6, 6}, {-1, 0, 0}, Quat::identity(), {}}));
  std::vector<PolyhedronCollisionRecord> log;
  md.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log.push_back(c); });
  md.run_until(1.0);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NEAR(log[0].time, 0.5, 1e-9);
  // The record's a is either body; the impulse on body 0 is m * delta v = 1 * (-1 - 1).
  const double sign = log[0].a == 0 ? 1.0 : -1.0;
  EXPECT_NEAR(sign * log[0].normal.x, 1.0, 1e-12);
  EXPECT_NEAR(sign * log[0].impulse_on_a.x, -2.0, 1e-9);
  const std::vector<Vec3> v = md.velocities(), w = md.angular_velocities();
  EXPECT_NEAR(v[0].x, -1.0, 1e-12);
  EXPECT_NEAR(v[1].x, 1.0, 1e-12);
  EXPECT_NEAR(norm(w[0]) + norm(w[1]), 0.0, 1e-12);  // face on face through the centres: no spin
  // Back where they started, moving apart: both travelled 0.5 in and 0.5 out.
  const std::vector<Vec3> x = md.unwrapped_positions();
  EXPECT_NEAR(x[0].x, 4.0, 1e-9);
  EXPECT_NEAR(x[1].x, 6.0, 1e-9);
  // The virial sum is (R_a - R_b) . J_a = (-1) * (-2) = 2 per collision.
  EXPECT_NEAR(md.collision_virial_sum(), 2.0, 1e-8);
}

TEST(HardPolyhedronMD, SpinningPairsHitAtThePredictedTimeAndConserveEnergyAndMomenta) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int collided = 0;
  for (int trial = 0; trial < 20; ++trial) {
    FreeFlight a{{10, 10, 10},
                 random_unit(rng) * 0.3,
                 random_orientation(rng),
                 random_unit(rng) * (3.0 * u01(rng))};
    const Vec3 direction = random_unit(rng);
    FreeFlight b{a.position + direction * (2.2 + u01(rng)),
                 (-direction + 0.2 * random_unit(rng)) * (0.5 + u01(rng)), random_orientation(rng),
                 random_unit(rng) * (3.0 * u01(rng))};
    const PredictedContact expected =
        predict_collision(cube, a, cube, b, 20.0, 1e-10 * std::sqrt(0.75));
    // One cell: no crossings before the contact, so the engine predicts over the same span.
    HardPolyhedronOptions options;
    options.max_cells_per_axis = 1;
    HardPolyhedronMD md(cube, 1.0, Box::cube(20.0), two_bodies(a, b), options);
    std::vector<PolyhedronCollisionRecord> log;
    md.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log.push_back(c); });
    const double energy = md.kinetic_energy();
    const Vec3 p = md.momentum(), l = md.angular_momentum();
    md.run_until(5.0);
    ASSERT_EQ(expected.found && expected.time < 5.0, !log.empty()) << "trial " << trial;
    if (log.empty()) continue;
    ++collided;
    EXPECT_NEAR(log[0].time, expected.time, 1e-9) << "trial " << trial;
    EXPECT_NEAR(md.kinetic_energy(), energy, 1e-13 * energy) << "trial " << trial;
    EXPECT_LT(vector_error(md.momentum(), p, 1.0), 1e-14) << "trial " << trial;
    // |L| about the origin is ~ m |R| |v| ~ 10: round-off of 1e-14 relative.
    EXPECT_LT(vector_error(md.angular_momentum(), l, 10.0), 1e-13) << "trial " << trial;
    EXPECT_GT(norm(log[0].impulse_on_a), 0.0);
    md.check_no_overlaps();
  }
  EXPECT_GE(collided, 12);  // most of the aimed pairs meet
}

TEST(HardPolyhedronMD, CellGridAgreesWithOneCellAllPairs) {
  // The same fluid with the full grid (4^3 cells) and with one cell (every pair a neighbour):
  // the first 400 collisions must be the same pairs at the same times.
  const LatticeStartParams start{
      .bodies_per_axis = 5, .packing_fraction = 0.3, .kT = 1.0, .seed = 5};
  HardPolyhedronMD grid = HardPolyhedronMD::cube_lattice(1.0, start);
  HardPolyhedronOptions one_cell;
  one_cell.max_cells_per_axis = 1;
  HardPolyhedronMD all_pairs = HardPolyhedronMD::cube_lattice(1.0, start, one_cell);
  ASSERT_GE(grid.cells_per_axis()[0], 3);
  ASSERT_EQ(all_pairs.cells_per_axis()[0], 1);
  std::vector<PolyhedronCollisionRecord> log_grid, log_all;
  grid.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log_grid.push_back(c); });
  all_pairs.set_collision_observer(
      [&](const PolyhedronCollisionRecord& c) { log_all.push_back(c); });
  grid.run_collisions(400);
  all_pairs.run_collisions(400);
  ASSERT_EQ(log_grid.size(), 400u);
  ASSERT_EQ(log_all.size(), 400u);
  for (std::size_t k = 0; k < 400; ++k) {
    const auto [a1, b1] = std::minmax(log_grid[k].a, log_grid[k].b);
    const auto [a2, b2] = std::minmax(log_all[k].a, log_all[k].b);
    ASSERT_EQ(a1, a2) << "collision " << k;
    ASSERT_EQ(b1, b2) << "collision " << k;
    ASSERT_NEAR(log_grid[k].time, log_all[k].time, 1e-8) << "collision " << k;
  }
  EXPECT_GT(grid.cell_crossings(), 0u);
}

TEST(HardPolyhedronMD, IterationCapOnlyAddsRechecksNotDifferentPhysics) {
  const LatticeStartParams start{
      .bodies_per_axis = 4, .packing_fraction = 0.35, .kT = 1.0, .seed = 9};
  // The default cap of 1 distance evaluation per call against a cap that is hardly ever hit.
  HardPolyhedronOptions uncapped;
  uncapped.max_iterations = 10000;
  HardPolyhedronMD reference = HardPolyhedronMD::cube_lattice(1.0, start, uncapped);
  HardPolyhedronMD md = HardPolyhedronMD::cube_lattice(1.0, start);
  std::vector<PolyhedronCollisionRecord> log_ref, log_cap;
  reference.set_collision_observer(
      [&](const PolyhedronCollisionRecord& c) { log_ref.push_back(c); });
  md.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log_cap.push_back(c); });
  reference.run_collisions(300);
  md.run_collisions(300);
  EXPECT_GT(md.rechecks(), 100u * reference.rechecks() + 1000u);
  ASSERT_EQ(log_cap.size(), 300u);
  for (std::size_t k = 0; k < 300; ++k) {
    ASSERT_EQ(std::minmax(log_ref[k].a, log_ref[k].b), std::minmax(log_cap[k].a, log_cap[k].b))
        << "collision " << k;
    ASSERT_NEAR(log_ref[k].time, log_cap[k].time, 1e-8) << "collision " << k;
  }
}

TEST(HardPolyhedronMD, HeavierCubesRunTheUnitMassFluidSlowedBySqrtMass) {
  // Mass 4 at the same kT: every velocity and angular velocity is half the unit-mass one (the
  // inertia is the solid cube's, m a^2 / 6), so the same collisions happen at twice the times.
  // A factor 4 (a power of two) makes the scaling exact in floating point.
  const LatticeStartParams light{
      .bodies_per_axis = 4, .packing_fraction = 0.35, .kT = 1.0, .seed = 3, .mass = 1.0};
  LatticeStartParams heavy = light;
  heavy.mass = 4.0;
  HardPolyhedronMD a = HardPolyhedronMD::cube_lattice(1.0, light);
  HardPolyhedronMD b = HardPolyhedronMD::cube_lattice(1.0, heavy);
  EXPECT_EQ(b.mass(), 4.0);
  EXPECT_NEAR(b.translational_temperature(), 1.0, 1e-14);
  EXPECT_NEAR(b.rotational_temperature(), 1.0, 1e-14);
  std::vector<PolyhedronCollisionRecord> log_a, log_b;
  a.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log_a.push_back(c); });
  b.set_collision_observer([&](const PolyhedronCollisionRecord& c) { log_b.push_back(c); });
  a.run_collisions(300);
  b.run_collisions(300);
  ASSERT_EQ(log_a.size(), 300u);
  ASSERT_EQ(log_b.size(), 300u);
  for (std::size_t k = 0; k < 300; ++k) {
    ASSERT_EQ(std::minmax(log_a[k].a, log_a[k].b), std::minmax(log_b[k].a, log_b[k].b))
        << "collision " << k;
    ASSERT_NEAR(log_b[k].time, 2.0 * log_a[k].time, 1e-9 * log_b[k].time) << "collision " << k;
    // The impulse is m times a velocity change: 4 x 1/2.
    ASSERT_LT(norm(log_b[k].impulse_on_a - 2.0 * log_a[k].impulse_on_a),
              1e-9 * norm(log_b[k].impulse_on_a))
        << "collision " << k;
  }
  EXPECT_NEAR(b.temperature(), 1.0, 1e-12);
  EXPECT_THROW(HardPolyhedronMD::cube_lattice(1.0, {.mass = 0.0}), Error);
}

TEST(HardPolyhedronMD, FluidMeltsWithoutOverlapsConservingAndReachingEquipartition) {
  // 125 aligned cubes at phi = 0.35, T_trans = T_rot = 1 at the start, melted by 2 10^4
  // collisions (~320 per cube).
  const LatticeStartParams start{
      .bodies_per_axis = 5, .packing_fraction = 0.35, .kT = 1.0, .seed = 11};
  HardPolyhedronMD md = HardPolyhedronMD::cube_lattice(1.0, start);
  EXPECT_NEAR(md.packing_fraction(), 0.35, 1e-14);
  EXPECT_NEAR(md.translational_temperature(), 1.0, 1e-14);
  EXPECT_NEAR(md.rotational_temperature(), 1.0, 1e-14);
  EXPECT_NEAR(norm(md.momentum()), 0.0, 1e-12);
  EXPECT_NEAR(cubatic_order(md.orientations()), 1.0, 1e-12);
  const double energy = md.kinetic_energy();
  md.run_collisions(5000);  // melt
  double ratio_sum = 0.0;
  const int snapshots = 30;
  for (int k = 0; k < snapshots; ++k) {
    md.run_collisions(500);
    ratio_sum += md.translational_temperature() / md.rotational_temperature();
  }
  md.check_no_overlaps();
  EXPECT_EQ(md.total_collisions(), 20000u);
  EXPECT_NEAR(md.kinetic_energy(), energy, 1e-11 * energy);
  EXPECT_LT(norm(md.momentum()), 1e-11);
  // Snapshots of T_trans / T_rot scatter by ~ sqrt(4 / (3N)) = 0.1 each, correlated over a few
  // snapshots: the mean of 30 is within 0.06 of 1 by a wide margin.
  EXPECT_NEAR(ratio_sum / snapshots, 1.0, 0.06);
  // Isotropic orientations of 125 cubes give P4 ~ 0.1-0.2 (the maximum over directions of noise).
  EXPECT_LT(cubatic_order(md.orientations()), 0.3);
  const double z = md.compressibility_factor();
  // A dense fluid, melting included: hard spheres (B2 = 4 v) have Z = 5.2 at 0.35 (Carnahan-
  // Starling); cubes (B2 = 5.5 v) more. The validation test pins Z down; this is a sanity range.
  EXPECT_GT(z, 5.0);
  EXPECT_LT(z, 12.0);
}

TEST(HardPolyhedronMD, BadInputGivesClearErrors) {
  const ConvexPolyhedron cube = ConvexPolyhedron::cube(1.0);
  // Overlapping start, naming the pair.
  try {
    HardPolyhedronMD md(
        cube, 1.0, Box::cube(10.0),
        two_bodies({{4, 5, 5}, {}, Quat::identity(), {}}, {{4.9, 5, 5}, {}, Quat::identity(), {}}));
    FAIL() << "no error for overlapping cubes";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("bodies 0 and 1 overlap"), std::string::npos) << e.what();
  }
  // Touching faces are fine.
  EXPECT_NO_THROW(HardPolyhedronMD(
      cube, 1.0, Box::cube(10.0),
      two_bodies({{4, 5, 5}, {}, Quat::identity(), {}}, {{5, 5, 5}, {}, Quat::identity(), {}})));
  // Packing fractions at or above 1 (space filling) and non-positive.
  EXPECT_THROW(HardPolyhedronMD::cube_lattice(1.0, {.bodies_per_axis = 4, .packing_fraction = 1.0}),
               Error);
  EXPECT_THROW(HardPolyhedronMD::cube_lattice(1.0, {.bodies_per_axis = 4, .packing_fraction = 0.0}),
               Error);
  EXPECT_THROW(
      HardPolyhedronMD::cube_lattice(1.0, {.bodies_per_axis = 4, .packing_fraction = -0.2}), Error);
  // A box shorter than twice the circumscribed diameter (2 sqrt 3 = 3.46) on one axis.
  try {
    HardPolyhedronMD md(
        cube, 1.0, Box({0, 0, 0}, {10, 3.4, 10}),
        two_bodies({{2, 1, 2}, {}, Quat::identity(), {}}, {{6, 1, 6}, {}, Quat::identity(), {}}));
    FAIL() << "no error for a short box";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("axis y"), std::string::npos) << e.what();
  }
  EXPECT_THROW(HardPolyhedronMD::cube_lattice(1.0, {.bodies_per_axis = 2, .packing_fraction = 0.3}),
               Error);  // 2 cubes per axis: box 2.99 < 3.46
  // A cuboid 1 x 1 x 2 is not a spherical top.
  std::vector<Vec3> corners;
  for (const double x : {-0.5, 0.5})
    for (const double y : {-0.5, 0.5})
      for (const double z : {-1.0, 1.0}) corners.push_back({x, y, z});
  const ConvexPolyhedron cuboid = ConvexPolyhedron::from_vertices(corners);
  try {
    HardPolyhedronMD md(
        cuboid, 1.0, Box::cube(10.0),
        two_bodies({{2, 2, 2}, {}, Quat::identity(), {}}, {{6, 6, 6}, {}, Quat::identity(), {}}));
    FAIL() << "no error for a cuboid";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("spherical top"), std::string::npos) << e.what();
  }
  // Unequal lists, no bodies, bad mass.
  HardPolyhedronStart uneven =
      two_bodies({{2, 2, 2}, {}, Quat::identity(), {}}, {{6, 6, 6}, {}, Quat::identity(), {}});
  uneven.velocities.pop_back();
  EXPECT_THROW(HardPolyhedronMD(cube, 1.0, Box::cube(10.0), uneven), Error);
  EXPECT_THROW(HardPolyhedronMD(cube, 1.0, Box::cube(10.0), HardPolyhedronStart{}), Error);
  EXPECT_THROW(HardPolyhedronMD(cube, 0.0, Box::cube(10.0),
                                two_bodies({{2, 2, 2}, {}, Quat::identity(), {}},
                                           {{6, 6, 6}, {}, Quat::identity(), {}})),
               Error);
  HardPolyhedronMD md(
      cube, 1.0, Box::cube(10.0),
      two_bodies({{2, 2, 2}, {}, Quat::identity(), {}}, {{6, 6, 6}, {}, Quat::identity(), {}}));
  md.run_until(1.0);
  EXPECT_THROW(md.run_until(0.5), Error);
}
