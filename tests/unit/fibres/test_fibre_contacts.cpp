#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"
#include "mesopart/fibres/fibre_set.hpp"
#include "mesopart/fibres/segment_distance.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart {
namespace {

Vec3 random_axis(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double z = 2.0 * u(rng) - 1.0, phi = 2.0 * std::numbers::pi * u(rng);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

struct Spec {
  Box box;
  std::size_t n;
  double l_min, l_max;  // L drawn uniform in [l_min, l_max] (L = D: spheres, below)
  double d_min, d_max;
  bool spheres = false;
  // Centres drawn in [lo - spill, hi + spill) (bounded axes may hold fibres outside the box;
  // on periodic axes the spill tests the folding).
  double spill = 0.0;
  // Centres confined to [lo, lo + cluster) on every axis when > 0 (a clump in a large box).
  double clump = 0.0;
};

FibreSet random_fibres(const Spec& s, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FibreSet f;
  f.box = s.box;
  for (std::size_t k = 0; k < s.n; ++k) {
    Vec3 c;
    for (int a = 0; a < 3; ++a) {
      const double lo = s.box.lo()[a] - s.spill;
      const double width = s.clump > 0 ? s.clump : s.box.length(a) + 2 * s.spill;
      c[a] = lo + width * u(rng);
    }
    const double d = s.d_min + (s.d_max - s.d_min) * u(rng);
    const double l = s.spheres ? d : s.l_min + (s.l_max - s.l_min) * u(rng);
    f.add(c, random_axis(rng), std::max(l, d), d);
  }
  return f;
}

// The oracle: every pair i < j and every image shift in {-1, 0, 1}^3 (0 on bounded axes) of
// the centres folded by Box::wrap. Folded centres differ by less than a box length on each
// axis, and a contact needs less than one, so no other shift can touch. Loops in (i, j, shift)
// order, so the list comes out sorted.
std::vector<FibreContact> brute_force_contacts(const FibreSet& f, double delta) {
  std::vector<Vec3> c = f.centre;
  for (Vec3& x : c) {
    Image ignored{0, 0, 0};
    f.box.wrap(x, ignored);
  }
  int range[3];
  for (int k = 0; k < 3; ++k) range[k] = f.box.periodic(k) ? 1 : 0;
  std::vector<FibreContact> out;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i + 1; j < f.size(); ++j)
      for (int sx = -range[0]; sx <= range[0]; ++sx)
        for (int sy = -range[1]; sy <= range[1]; ++sy)
          for (int sz = -range[2]; sz <= range[2]; ++sz) {
            const Vec3 shift{sx * f.box.length(0), sy * f.box.length(1), sz * f.box.length(2)};
            const double d2 = closest_points(c[i], f.axis[i], f.half_segment(i), c[j] + shift,
                                             f.axis[j], f.half_segment(j))
                                  .distance2;
            const double gap = std::sqrt(d2) - 0.5 * (f.diameter[i] + f.diameter[j]);
            if (gap <= delta)
              out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j),
                             Image{sx, sy, sz}, gap});
          }
  return out;
}

void expect_same_contacts(const std::vector<FibreContact>& got,
                          const std::vector<FibreContact>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(std::tie(got[k].i, got[k].j, got[k].shift),
              std::tie(want[k].i, want[k].j, want[k].shift))
        << "contact " << k;
    EXPECT_NEAR(got[k].gap, want[k].gap, 1e-12) << "contact " << k;
  }
}

// Pairs that meet through more than one image (only possible below three cells per axis).
std::size_t multi_image_pairs(const std::vector<FibreContact>& c) {
  std::size_t count = 0;
  for (std::size_t k = 1; k < c.size(); ++k)
    count += (c[k].i == c[k - 1].i && c[k].j == c[k - 1].j) ? 1 : 0;
  return count;
}

TEST(FibreContacts, MatchTheBruteForceOracleInAPeriodicBoxOfManyCells) {
  const double delta = 0.1;
  const FibreSet f = random_fibres({Box::cube(16.0), 500, 1.0, 4.0, 0.2, 0.6, false, 3.0}, 1);
  const auto got = find_fibre_contacts(f, delta);
  const auto want = brute_force_contacts(f, delta);
  EXPECT_GT(want.size(), 200u);
  expect_same_contacts(got, want);
}

TEST(FibreContacts, FindEveryImageInABoxJustLongerThanAFibre) {
  // Box lengths 1.05, 1.6 and 2.3 times L_max + delta: one, one and two cells, so pairs meet
  // through two (or more) images at once.
  const double delta = 0.2, reach = 3.0 + delta;
  const Box box({0, 0, 0}, {1.05 * reach, 1.6 * reach, 2.3 * reach});
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const FibreSet f = random_fibres({box, 150, 1.5, 3.0, 0.3, 1.0, false, 0.5}, seed);
    const auto got = find_fibre_contacts(f, delta);
    const auto want = brute_force_contacts(f, delta);
    EXPECT_GE(multi_image_pairs(want), 3u);
    expect_same_contacts(got, want);
  }
}

TEST(FibreContacts, MatchTheOracleWithBoundedAxesAndFibresOutsideTheBox) {
  const double delta = 0.05;
  // Periodic x only; y and z bounded, with centres up to 2 outside the box on every side.
  const Box mixed({-3, 0, 5}, {9, 12, 17}, {true, false, false});
  const FibreSet f = random_fibres({mixed, 500, 1.0, 5.0, 0.3, 0.8, false, 2.0}, 4);
  expect_same_contacts(find_fibre_contacts(f, delta), brute_force_contacts(f, delta));
  // Every axis bounded.
  const Box closed({0, 0, 0}, {10, 10, 10}, {false, false, false});
  const FibreSet g = random_fibres({closed, 500, 1.0, 5.0, 0.3, 0.8, false, 1.0}, 5);
  expect_same_contacts(find_fibre_contacts(g, delta), brute_force_contacts(g, delta));
  // Bounded along x with the periodic y one cell wide.
  const Box thin({0, 0, 0}, {20, 3.2, 9}, {false, true, true});
  const FibreSet h = random_fibres({thin, 300, 2.0, 3.0, 0.8, 1.2, false, 0.0}, 6);
  const auto want = brute_force_contacts(h, delta);
  EXPECT_GT(multi_image_pairs(want), 0u);
  expect_same_contacts(find_fibre_contacts(h, delta), want);
}

TEST(FibreContacts, MatchTheOracleForSpheresAndMixedDiameters) {
  const double delta = 0.05;
  const FibreSet f = random_fibres({Box::cube(8.0), 500, 0, 0, 0.3, 1.0, true, 0.0}, 7);
  const auto want = brute_force_contacts(f, delta);
  EXPECT_GT(want.size(), 200u);
  expect_same_contacts(find_fibre_contacts(f, delta), want);
  // Spheres in a box of one cell along x: each meets the other's two images.
  const FibreSet g = random_fibres({Box({0, 0, 0}, {1.2, 6, 6}), 60, 0, 0, 0.5, 1.0, true, 0.0}, 8);
  const auto want_g = brute_force_contacts(g, delta);
  EXPECT_GT(multi_image_pairs(want_g), 5u);
  expect_same_contacts(find_fibre_contacts(g, delta), want_g);
}

TEST(FibreContacts, MatchTheOracleForAClumpInAHugeBox) {
  // 300 fibres near the corner of a periodic box of 200: the grid would have ~10^6 cells of
  // L_max + delta and is coarsened; the clump straddles the periodic boundary.
  const Box box({0, 0, 0}, {200, 200, 200});
  Spec s{box, 300, 1.0, 2.0, 0.2, 0.5, false, 3.0};
  s.clump = 6.0;
  const FibreSet f = random_fibres(s, 9);
  const auto want = brute_force_contacts(f, 0.1);
  EXPECT_GT(want.size(), 100u);
  expect_same_contacts(find_fibre_contacts(f, 0.1), want);
}

TEST(FibreContacts, SameResultForAnyThreadCount) {
  const FibreSet f = random_fibres({Box::cube(30.0), 3000, 2.0, 6.0, 0.3, 0.6, false, 0.0}, 10);
#ifdef MESOPART_HAVE_OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = find_fibre_contacts(f, 0.1);
  omp_set_num_threads(3);
  const auto three = find_fibre_contacts(f, 0.1);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(std::tie(one[k].i, one[k].j, one[k].shift),
              std::tie(three[k].i, three[k].j, three[k].shift));
    ASSERT_EQ(one[k].gap, three[k].gap);
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(FibreContacts, KnownGeometryAndShiftConvention) {
  FibreSet f;
  f.box = Box::cube(10.0);
  // Two rods along x, tip to tip across the x boundary: j (index 1) at x = 8.6 is folded
  // already; its image at 8.6 - 10 = -1.4 touches i at x = 1.5. Segment ends 0.5 and -0.4
  // apart by 0.9 on the axis, minus D = 1: gap -0.1.
  f.add({1.5, 5, 5}, {1, 0, 0}, 3.0, 1.0);
  f.add({8.6, 5, 5}, {1, 0, 0}, 3.0, 1.0);
  // A sphere touching nothing, given outside the box (folded to (5, 5, 1)).
  f.add({5, 5, -9}, {0, 0, 1}, 1.0, 1.0);
  const auto c = find_fibre_contacts(f, 0.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].i, 0u);
  EXPECT_EQ(c[0].j, 1u);
  EXPECT_EQ(c[0].shift, (Image{-1, 0, 0}));
  EXPECT_NEAR(c[0].gap, -0.1, 1e-12);
  const auto folded = fold_fibre_centres(f);
  EXPECT_NEAR(folded[2].z, 1.0, 1e-12);
  // delta decides: with j's image at -1.9 (segment end -0.9) the gap is 0.4; it connects at
  // delta = 0.4, not at 0.39.
  f.centre[1].x = 8.1;
  EXPECT_EQ(find_fibre_contacts(f, 0.39).size(), 0u);
  ASSERT_EQ(find_fibre_contacts(f, 0.4 + 1e-12).size(), 1u);
}

TEST(FibreContacts, BadInputIsAnError) {
  FibreSet f;
  f.box = Box::cube(5.0);
  f.add({1, 1, 1}, {1, 0, 0}, 3.0, 1.0);
  f.add({2, 2, 2}, {0, 1, 0}, 3.0, 1.0);
  EXPECT_THROW(find_fibre_contacts(f, -0.1), Error);
  EXPECT_THROW(find_fibre_contacts(f, 2.5), Error);  // the box is not longer than L + delta
  f.centre[1].x = std::nan("");
  EXPECT_THROW(find_fibre_contacts(f, 0.1), Error);
  EXPECT_TRUE(find_fibre_contacts(FibreSet{}, 0.1).empty());
}

// Excluded volume of two isotropic spherocylinders of length L (tip to tip) and diameter D:
// V_ex = (4 pi / 3) D^3 + 2 pi D^2 l + (pi / 2) D l^2, l = L - D the axis segment (Onsager).
double excluded_volume(double l_tip, double d) {
  const double l = l_tip - d;
  return 4.0 * std::numbers::pi / 3.0 * d * d * d + 2.0 * std::numbers::pi * d * d * l +
         0.5 * std::numbers::pi * d * l * l;
}

// A uniformly random rotation: Shoemake's unit quaternion (w, q) from three uniforms.
struct RandomRotation {
  double w;
  Vec3 q;
  explicit RandomRotation(const std::array<double, 3>& r) {
    const double a = std::sqrt(1 - r[0]), b = std::sqrt(r[0]);
    const double t1 = 2 * std::numbers::pi * r[1], t2 = 2 * std::numbers::pi * r[2];
    w = b * std::cos(t2);
    q = {a * std::sin(t1), a * std::cos(t1), b * std::sin(t2)};
  }
  Vec3 operator()(const Vec3& v) const {
    const Vec3 t = 2.0 * cross(q, v);
    return v + w * t + cross(q, t);
  }
};

// Monte Carlo of the connectivity test over random pairs. The angle g between the axes is
// what V_ex depends on, and cos g is uniform for isotropic axes: it is stratified (2 samples
// in each of samples/2 equal strata of cos g, which removes most of the variance). In the
// frame of the first axis (z) the second lies in the xz plane, and its centre is uniform in the
// box that holds every touching position (half widths h sin g + D, D, h + h cos g + D), each
// hit weighted by that box's volume (unbiased for any box that holds them all; this one is hit
// 50-90 % of the time). The whole pair is then turned by a uniformly random rotation, so the
// test sees arbitrary orientations. Returns {estimate, standard error}.
std::pair<double, double> sampled_excluded_volume(double l_tip, double d, int samples,
                                                  unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 0.5 * (l_tip - d);
  const int strata = samples / 2;
  double sum = 0, var = 0;
  for (int k = 0; k < strata; ++k) {
    double w[2];
    for (double& wk : w) {
      const double c = (k + u(rng)) / strata, s = std::sqrt(1 - c * c);
      const Vec3 half{h * s + d, d, h + h * c + d};
      const Vec3 r{half.x * (2 * u(rng) - 1), half.y * (2 * u(rng) - 1), half.z * (2 * u(rng) - 1)};
      const RandomRotation turn({u(rng), u(rng), u(rng)});
      const Vec3 a = turn({0, 0, 1}), b = turn({s, 0, c}), p = turn(r);
      wk = spherocylinder_gap({0, 0, 0}, a, h, d, p, b, h, d) <= 0.0
               ? 8.0 * half.x * half.y * half.z
               : 0.0;
    }
    sum += w[0] + w[1];
    var += 0.25 * (w[0] - w[1]) * (w[0] - w[1]);  // of the stratum's mean
  }
  return {sum / (2.0 * strata), std::sqrt(var) / strata};
}

TEST(FibreContacts, ExcludedVolumeOfIsotropicSpherocylinders) {
  for (const double aspect : {1.0, 10.0}) {
    const double exact = excluded_volume(aspect, 1.0);
    const auto [estimate, error] = sampled_excluded_volume(aspect, 1.0, 600000, 11);
    EXPECT_LT(error / exact, 0.0015) << "L/D = " << aspect;  // the check below means something
    EXPECT_NEAR(estimate / exact, 1.0, 0.005) << "L/D = " << aspect << ": " << estimate
                                              << " +- " << error << " vs " << exact;
  }
}

TEST(FibreContacts, ContactCountOfSoftCoreFibresMatchesTheExcludedVolume) {
  // The search end to end: N uniform, isotropic fibres in a periodic box meet in
  // N (N - 1) / 2 * V_ex / V contacts on average (images included), and the pairs' contact
  // indicators are uncorrelated, so the count scatters like a Poisson number.
  for (const double aspect : {1.0, 10.0}) {
    const std::size_t n = 10000;
    const double target = 5e4;
    const double pairs = 0.5 * n * (n - 1.0);
    const double side = std::cbrt(pairs * excluded_volume(aspect, 1.0) / target);
    const FibreSet f = random_fibres({Box::cube(side), n, aspect, aspect, 1.0, 1.0, false, 0.0},
                                     12 + static_cast<unsigned>(aspect));
    const double count = static_cast<double>(find_fibre_contacts(f, 0.0).size());
    EXPECT_NEAR(count / target, 1.0, 5.0 / std::sqrt(target)) << "L/D = " << aspect;
  }
}

}  // namespace
}  // namespace mesopart
