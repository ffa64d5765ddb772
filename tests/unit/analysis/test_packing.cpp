#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/analysis/packing.hpp"
#include "mesopart/core/box.hpp"
#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/particle_data.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

constexpr double kPi = std::numbers::pi;
const double kFccFraction = kPi / (3.0 * std::numbers::sqrt2);

double ball(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}
double cap(double r, double h) {
  return kPi * h * h * (3.0 * r - h) / 3.0;
}

void expect_relative(double value, double expected, double tolerance) {
  EXPECT_NEAR(value, expected, tolerance * std::abs(expected)) << "expected " << expected;
}

// An fcc lattice of touching spheres (radius a / (2 sqrt 2)) filling a periodic cube of
// `cells` unit cells; species 1 on the first basis site of each cell, 0 on the other three.
ParticleData fcc_touching(int cells, double a, Box& box) {
  box = Box::cube(cells * a);
  const std::size_t n = 4 * static_cast<std::size_t>(cells) * cells * cells;
  const auto sites = lattice_for_count(LatticeType::fcc, n, box);
  ParticleData p;
  const double r = a / (2.0 * std::numbers::sqrt2);
  for (std::size_t i = 0; i < sites.size(); ++i)
    p.add(sites[i], {}, 1.0, r, i % 4 == 0 ? 1 : 0, static_cast<std::int64_t>(i));
  return p;
}

}  // namespace

TEST(SphereBoxVolume, FullyInsideIsTheBall) {
  expect_relative(sphere_box_volume({1, 2, 3}, 0.7, {0, 0, 0}, {5, 5, 5}), ball(0.7), 1e-15);
  // Touching the faces from inside is still inside.
  expect_relative(sphere_box_volume({1, 1, 1}, 1.0, {0, 0, 0}, {2, 2, 2}), ball(1.0), 1e-15);
  EXPECT_EQ(sphere_box_volume({0, 0, 0}, 1.0, {1.0, -5, -5}, {3, 5, 5}), 0.0);
  // Disjoint although every axis range overlaps: the box corner is beyond the sphere.
  EXPECT_EQ(sphere_box_volume({0, 0, 0}, 1.0, {0.6, 0.6, 0.6}, {3, 3, 3}), 0.0);
}

TEST(SphereBoxVolume, OneFaceCutRemovesACap) {
  const double r = 1.3, h = 0.45;
  const double expected = ball(r) - cap(r, h);
  // The cut face on each axis and each side.
  for (int d = 0; d < 3; ++d) {
    Vec3 lo{-5, -5, -5}, hi{5, 5, 5};
    hi[d] = r - h;
    expect_relative(sphere_box_volume({0, 0, 0}, r, lo, hi), expected, 1e-13);
    Vec3 lo2{-5, -5, -5};
    lo2[d] = -(r - h);
    expect_relative(sphere_box_volume({0, 0, 0}, r, lo2, {5, 5, 5}), expected, 1e-13);
  }
  // Two opposite faces: a slab of the ball.
  expect_relative(sphere_box_volume({0, 0, 0}, r, {-5, -5, -0.2}, {5, 5, 0.9}),
                  ball(r) - cap(r, r - 0.9) - cap(r, r - 0.2), 1e-13);
}

TEST(SphereBoxVolume, CentredOnFaceEdgeCorner) {
  const double r = 0.8;
  const Vec3 c{1.0, 2.0, 3.0};
  const double big = 10.0;
  // Face z = c.z: half.
  expect_relative(sphere_box_volume(c, r, {-big, -big, c.z}, {big, big, big}), ball(r) / 2, 1e-12);
  // Edge along z (x = c.x, y = c.y): a quarter, through the quadrature.
  expect_relative(sphere_box_volume(c, r, {c.x, c.y, -big}, {big, big, big}), ball(r) / 4, 1e-10);
  expect_relative(sphere_box_volume(c, r, {-big, c.y, -big}, {c.x, big, big}), ball(r) / 4, 1e-10);
  // Corner: an eighth.
  expect_relative(sphere_box_volume(c, r, {c.x, c.y, c.z}, {big, big, big}), ball(r) / 8, 1e-10);
  expect_relative(sphere_box_volume(c, r, {-big, -big, -big}, {c.x, c.y, c.z}), ball(r) / 8, 1e-10);
}

TEST(SphereBoxVolume, BoxInsideTheSphere) {
  const Vec3 lo{0.1, -0.2, 0.05}, hi{0.4, 0.3, 0.5};
  EXPECT_DOUBLE_EQ(sphere_box_volume({0.2, 0.0, 0.3}, 1.0, lo, hi), 0.3 * 0.5 * 0.45);
}

// A box with all six faces inside the sphere but no two caps meeting (d_i^2 + d_j^2 >= r^2 for
// every pair of adjacent faces): exactly the ball minus six caps. Every face cuts, so this runs
// the quadrature with kinks at all edge tangencies.
TEST(SphereBoxVolume, SixDisjointCapsAreExact) {
  const double r = 1.0;
  const Vec3 lo{-0.8, -0.7, -0.95}, hi{0.9, 0.85, 0.75};
  double expected = ball(r);
  for (int d = 0; d < 3; ++d) expected -= cap(r, r + lo[d]) + cap(r, r - hi[d]);
  expect_relative(sphere_box_volume({0, 0, 0}, r, lo, hi), expected, 1e-10);
  // The symmetric cube, shifted away from the origin.
  const double a = 0.75;
  expect_relative(sphere_box_volume({2, 3, 4}, r, {2 - a, 3 - a, 4 - a}, {2 + a, 3 + a, 4 + a}),
                  ball(r) - 6.0 * cap(r, r - a), 1e-10);
}

// Additivity: a box split by a plane gives two volumes that add up to the whole, for random
// awkward placements (each piece has different kinks, so quadrature errors would not cancel).
TEST(SphereBoxVolume, SplitBoxesAddUp) {
  CounterRng rng(11, StreamId::shape_sampling, 0);
  for (int trial = 0; trial < 200; ++trial) {
    const double r = 0.5 + rng.uniform();
    Vec3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      const double u = -1.6 * r + 2.2 * r * rng.uniform();
      lo[d] = u;
      hi[d] = u + 0.2 * r + 1.6 * r * rng.uniform();
    }
    const double whole = sphere_box_volume({0, 0, 0}, r, lo, hi);
    const int axis = trial % 3;
    Vec3 mid_hi = hi, mid_lo = lo;
    const double cut = lo[axis] + (hi[axis] - lo[axis]) * rng.uniform();
    mid_hi[axis] = cut;
    mid_lo[axis] = cut;
    const double parts =
        sphere_box_volume({0, 0, 0}, r, lo, mid_hi) + sphere_box_volume({0, 0, 0}, r, mid_lo, hi);
    EXPECT_NEAR(parts, whole, 1e-12 * ball(r)) << "trial " << trial;
    EXPECT_GE(whole, 0.0);
    EXPECT_LE(whole,
              std::min(ball(r), (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z)) * (1 + 1e-14));
  }
}

// Monte Carlo: 10^6 points in the box (clipped to the sphere's bounding cube), within 4
// standard errors of the hit fraction.
TEST(SphereBoxVolume, AgreesWithMonteCarlo) {
  struct Placement {
    Vec3 centre;
    double r;
    Vec3 lo, hi;
  };
  const std::vector<Placement> placements = {
      {{0.1, 0.2, -0.1}, 1.0, {-0.3, 0.4, -2.0}, {0.45, 2.0, 0.35}},  // edges and a corner
      {{0, 0, 0}, 1.0, {0.3, 0.4, 0.5}, {2, 2, 2}},                   // a corner sliver
      {{0.5, 0.5, 0.5}, 0.8, {0, 0, 0}, {1, 1, 1}},                   // caps meet, corners out
      {{0, 0, 0}, 1.2, {-0.2, -1.5, -0.9}, {0.1, 1.5, 1.1}},          // a thin slab, 4 faces
  };
  CounterRng rng(5, StreamId::shape_sampling, 1);
  const int samples = 1000000;
  for (const auto& pl : placements) {
    Vec3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::max(pl.lo[d], pl.centre[d] - pl.r);
      hi[d] = std::min(pl.hi[d], pl.centre[d] + pl.r);
    }
    const double box_volume = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    int hits = 0;
    for (int k = 0; k < samples; ++k) {
      Vec3 q;
      for (int d = 0; d < 3; ++d) q[d] = lo[d] + (hi[d] - lo[d]) * rng.uniform();
      if (norm2(q - pl.centre) <= pl.r * pl.r) ++hits;
    }
    const double f = static_cast<double>(hits) / samples;
    const double standard_error = box_volume * std::sqrt(f * (1 - f) / samples);
    const double exact = sphere_box_volume(pl.centre, pl.r, pl.lo, pl.hi);
    EXPECT_NEAR(exact, f * box_volume, 4 * standard_error);
    EXPECT_GT(standard_error, 0.0);
  }
}

// Swapping axes (all six permutations) and mirroring give the same volume.
TEST(SphereBoxVolume, SymmetricUnderAxisSwapsAndMirrors) {
  const Vec3 c{0.1, -0.2, 0.3};
  const double r = 1.1;
  const Vec3 lo{-0.5, -0.9, 0.2}, hi{0.7, 0.1, 1.9};
  const double reference = sphere_box_volume(c, r, lo, hi);
  EXPECT_GT(reference, 0.05);
  std::array<int, 3> perm{0, 1, 2};
  do {
    Vec3 pc, plo, phi;
    for (int d = 0; d < 3; ++d) {
      pc[d] = c[perm[d]];
      plo[d] = lo[perm[d]];
      phi[d] = hi[perm[d]];
    }
    expect_relative(sphere_box_volume(pc, r, plo, phi), reference, 1e-12);
    // Mirror axis 0 through the origin.
    Vec3 mc = pc, mlo = plo, mhi = phi;
    mc[0] = -pc[0];
    mlo[0] = -phi[0];
    mhi[0] = -plo[0];
    expect_relative(sphere_box_volume(mc, r, mlo, mhi), reference, 1e-12);
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(SphereBoxVolume, RejectsBadInput) {
  EXPECT_THROW(sphere_box_volume({0, 0, 0}, -1.0, {0, 0, 0}, {1, 1, 1}), Error);
  EXPECT_THROW(sphere_box_volume({0, 0, 0}, 1.0, {0, 0, 0}, {1, -1, 1}), Error);
  EXPECT_EQ(sphere_box_volume({0, 0, 0}, 0.0, {-1, -1, -1}, {1, 1, 1}), 0.0);
}

// Touching fcc spheres in a periodic box: pi / (3 sqrt 2). The lattice sits a quarter spacing
// from the faces, so every sphere near a face, edge or corner counts through its images.
TEST(PackingFraction, FccTouchingLatticeInPeriodicBox) {
  Box box;
  const ParticleData p = fcc_touching(5, 1.3, box);
  EXPECT_NEAR(packing_fraction(p, box), kFccFraction, 1e-9);
  EXPECT_NEAR(packing_fraction(p, box), 0.74048, 5e-6);
}

// Any region whose sides are whole multiples of the lattice cell holds the lattice's mean
// fraction, wherever it sits: inside the box, or straddling the periodic boundary (images).
TEST(PackingFraction, CommensurateSubRegions) {
  Box box;
  const double a = 1.3;
  const ParticleData p = fcc_touching(5, a, box);
  PackingOptions inside;
  inside.region = {{0.37 * a, 0.71 * a, 1.13 * a}, {2.37 * a, 3.71 * a, 2.13 * a}};
  EXPECT_NEAR(packing_fraction(p, box, inside), kFccFraction, 1e-9);
  PackingOptions straddling;
  straddling.region = {{-0.7 * a, 4.4 * a, 0.2 * a}, {1.3 * a, 6.4 * a, 5.2 * a}};
  EXPECT_NEAR(packing_fraction(p, box, straddling), kFccFraction, 1e-9);
  // A region that is not commensurate does not (a check that the region is used at all).
  PackingOptions odd;
  odd.region = {{0.0, 0.0, 0.0}, {0.3 * a, 0.3 * a, 0.3 * a}};
  EXPECT_GT(std::abs(packing_fraction(p, box, odd) - kFccFraction), 0.01);
}

TEST(PackingFraction, SpeciesFilter) {
  Box box;
  const ParticleData p = fcc_touching(4, 1.0, box);
  PackingOptions majority, minority, both;
  majority.count_species = {true, false};
  minority.count_species = {false, true};
  both.count_species = {true, true};
  EXPECT_NEAR(packing_fraction(p, box, majority), 0.75 * kFccFraction, 1e-9);
  EXPECT_NEAR(packing_fraction(p, box, minority), 0.25 * kFccFraction, 1e-9);
  EXPECT_NEAR(packing_fraction(p, box, both), kFccFraction, 1e-9);
  PackingOptions too_short;
  too_short.count_species = {true};
  EXPECT_THROW(packing_fraction(p, box, too_short), Error);
}

// A sphere crossing a bounded face counts only its inside part; across a periodic face its
// image brings the rest back.
TEST(PackingFraction, BoundedFacesCutPeriodicFacesWrap) {
  const double r = 0.5, h = 0.35;  // the sphere sticks out below z = 0 by h
  ParticleData p;
  p.add({1.0, 1.0, r - h}, {}, 1.0, r, 0, 0);
  const Box bounded({0, 0, 0}, {2, 2, 2}, {true, true, false});
  EXPECT_NEAR(packing_fraction(p, bounded) * 8.0, ball(r) - cap(r, h), 1e-14);
  const Box periodic({0, 0, 0}, {2, 2, 2}, {true, true, true});
  EXPECT_NEAR(packing_fraction(p, periodic) * 8.0, ball(r), 1e-14);
  // At a corner of a periodic box: eight images, each an eighth.
  ParticleData corner;
  corner.add({0.0, 0.0, 0.0}, {}, 1.0, r, 0, 0);
  EXPECT_NEAR(packing_fraction(corner, periodic) * 8.0, ball(r), 1e-13);
  EXPECT_NEAR(packing_fraction(corner, bounded) * 8.0, ball(r) / 2, 1e-13);
}

// Slabs of a third of a cell: they vary (layering), repeat with the cell, and average to the
// whole-box fraction.
TEST(PackingProfile, SlabsAverageToTheWholeAndRepeatWithTheCell) {
  Box box;
  const ParticleData p = fcc_touching(4, 1.0, box);
  const auto profile = packing_profile(p, box, 2, 12);
  ASSERT_EQ(profile.size(), 12u);
  double mean = 0.0;
  for (const double f : profile) mean += f / 12.0;
  EXPECT_NEAR(mean, packing_fraction(p, box), 1e-12);
  EXPECT_NEAR(mean, kFccFraction, 1e-9);
  for (int k = 0; k + 3 < 12; ++k) EXPECT_NEAR(profile[k], profile[k + 3], 1e-10) << k;
  const auto [lo, hi] = std::minmax_element(profile.begin(), profile.end());
  EXPECT_GT(*hi - *lo, 0.01);
  // Whole-cell slabs each hold the mean.
  for (const double f : packing_profile(p, box, 0, 4)) EXPECT_NEAR(f, kFccFraction, 1e-9);
  EXPECT_THROW(packing_profile(p, box, 3, 4), Error);
  EXPECT_THROW(packing_profile(p, box, 0, 0), Error);
}

TEST(PackingFraction, SameBitsForAnyThreadCount) {
  Box box;
  const ParticleData p = fcc_touching(11, 1.0, box);  // 5324 spheres: two sum blocks
  ASSERT_GT(p.n_local(), kSumBlock);
  PackingOptions opt;
  opt.region = {{0.3, 0.2, 0.1}, {7.7, 9.9, 10.6}};
#ifdef MESOPART_HAVE_OPENMP
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const double one = packing_fraction(p, box, opt);
  omp_set_num_threads(2);
  const double two = packing_fraction(p, box, opt);
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
#else
  const double one = packing_fraction(p, box, opt);
#endif
  EXPECT_GT(one, 0.7);
  EXPECT_LT(one, 0.78);
}
