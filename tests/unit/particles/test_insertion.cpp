#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <numbers>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/insertion.hpp"

using namespace mesopart;

namespace {

// Number of overlapping pairs, all pairs checked, minimum image on periodic axes.
std::size_t count_overlaps(const System& s) {
  const ParticleData& p = s.particles;
  std::size_t overlaps = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::size_t j = i + 1; j < p.n_local(); ++j) {
      const double contact = p.radius[i] + p.radius[j];
      if (norm2(s.box.min_image(p.x[i] - p.x[j])) < contact * contact) ++overlaps;
    }
  return overlaps;
}

double packing_fraction(const System& s) {
  double v = 0.0;
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    v += 4.0 / 3.0 * std::numbers::pi * std::pow(s.particles.radius[i], 3);
  return v / s.box.volume();
}

System cube_for(std::size_t n, const RadiusDistribution& radii, double phi) {
  System s;
  s.box = Box::cube(box_length_for_packing_fraction(n, radii.mean_radius_cubed(), phi));
  return s;
}

}  // namespace

TEST(Insertion, MonodisperseHasNoOverlapsAndRightCount) {
  const auto radii = RadiusDistribution::mono(0.5);
  System s = cube_for(2000, radii, 0.3);
  insert_random(s, 2000, radii, 0, ParticleMass::fixed(2.0), 11);
  ASSERT_EQ(s.particles.n_local(), 2000u);
  EXPECT_EQ(count_overlaps(s), 0u);
  EXPECT_NEAR(packing_fraction(s), 0.3, 1e-12);
  for (std::size_t i = 0; i < 2000; ++i) {
    EXPECT_TRUE(s.box.contains(s.particles.x[i]));
    EXPECT_EQ(s.particles.tag[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(s.particles.mass[i], 2.0);
    EXPECT_EQ(s.particles.v[i], Vec3{});
  }
}

TEST(Insertion, ReproducibleWithSeedAndDifferentWithAnother) {
  const auto radii = RadiusDistribution::lognormal(0.5, 0.2);
  auto make = [&](std::uint64_t seed) {
    System s = cube_for(500, radii, 0.25);
    insert_random(s, 500, radii, 0, ParticleMass::fixed(1.0), seed);
    return s;
  };
  const System a = make(5), b = make(5), c = make(6);
  ASSERT_EQ(a.particles.n_local(), 500u);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_NE(a.particles.x, c.particles.x);
  EXPECT_NE(a.particles.radius, c.particles.radius);
}

TEST(Insertion, SecondBatchAvoidsTheFirstAndContinuesTags) {
  const auto small = RadiusDistribution::mono(0.3);
  System s;  // 1000 x 0.3^3 + 500 x 0.6^3 = 135 (x 4 pi / 3) at packing fraction 0.25
  s.box = Box::cube(box_length_for_packing_fraction(1, 135.0, 0.25));
  insert_random(s, 1000, small, 0, ParticleMass::fixed(1.0), 1);
  // Same seed on purpose: the first tag salts the stream, so the batch is not a copy.
  insert_random(s, 500, RadiusDistribution::mono(0.6), 0, ParticleMass::from_density(3.0), 1);
  ASSERT_EQ(s.particles.n_local(), 1500u);
  EXPECT_EQ(count_overlaps(s), 0u);
  EXPECT_EQ(s.particles.tag[1000], 1000);
  EXPECT_EQ(s.particles.tag[1499], 1499);
  EXPECT_NEAR(s.particles.mass[1200], 3.0 * 4.0 / 3.0 * std::numbers::pi * 0.216, 1e-12);
}

TEST(Insertion, BidisperseExactFractionAndNoOverlaps) {
  const auto radii = RadiusDistribution::bidisperse(0.5, 0.7, 0.3);
  System s = cube_for(1000, radii, 0.3);
  insert_random(s, 1000, radii, 0, ParticleMass::fixed(1.0), 2);
  EXPECT_EQ(std::count(s.particles.radius.begin(), s.particles.radius.end(), 0.7), 300);
  EXPECT_EQ(std::count(s.particles.radius.begin(), s.particles.radius.end(), 0.5), 700);
  EXPECT_EQ(count_overlaps(s), 0u);
  EXPECT_NEAR(packing_fraction(s), 0.3, 1e-12);
}

TEST(Insertion, LognormalMedianAndSpread) {
  const double median = 0.4, sigma = 0.25;
  const auto radii = RadiusDistribution::lognormal(median, sigma);
  System s = cube_for(5000, radii, 0.2);
  insert_random(s, 5000, radii, 0, ParticleMass::fixed(1.0), 9);
  std::vector<double> r = s.particles.radius;
  std::nth_element(r.begin(), r.begin() + 2500, r.end());
  EXPECT_NEAR(r[2500] / median, 1.0, 0.03);
  double mean_log = 0, mean_log2 = 0;
  for (double v : s.particles.radius) {
    mean_log += std::log(v) / 5000.0;
    mean_log2 += std::log(v) * std::log(v) / 5000.0;
  }
  EXPECT_NEAR(std::sqrt(mean_log2 - mean_log * mean_log), sigma, 0.01);
  EXPECT_EQ(count_overlaps(s), 0u);
}

TEST(Insertion, BoundedBoxAndSubRegionKeepSpheresInside) {
  System s;
  s.box = Box({0, 0, 0}, {12, 12, 12}, {true, true, false});
  const auto radii = RadiusDistribution::lognormal(0.5, 0.3);
  insert_random(s, 400, radii, 0, ParticleMass::fixed(1.0), 4);
  for (std::size_t i = 0; i < 400; ++i) {
    EXPECT_GE(s.particles.x[i].z - s.particles.radius[i], 0.0);
    EXPECT_LE(s.particles.x[i].z + s.particles.radius[i], 12.0);
  }
  // A layer z in [8, 10): spheres wholly inside it on every axis it does not span.
  InsertionOptions opt;
  opt.region = InsertionRegion{{0, 2, 8}, {12, 10, 10}};
  insert_random(s, 50, RadiusDistribution::mono(0.4), 1, ParticleMass::fixed(1.0), 4, opt);
  for (std::size_t i = 400; i < 450; ++i) {
    const Vec3 x = s.particles.x[i];
    EXPECT_EQ(s.particles.species[i], 1);
    EXPECT_GE(x.z, 8.4);
    EXPECT_LE(x.z, 9.6);
    EXPECT_GE(x.y, 2.4);
    EXPECT_LE(x.y, 9.6);
    EXPECT_GE(x.x, 0.0);  // x spans the periodic axis: no margin
    EXPECT_LT(x.x, 12.0);
  }
  EXPECT_EQ(count_overlaps(s), 0u);
}

TEST(Insertion, ThinPeriodicBoxesUseTheMinimumImage) {
  // Along x the box is only 2.2 diameters long: a sphere's reach wraps around the axis, the
  // path where every cell is visited once with minimum images.
  System s;
  s.box = Box({0, 0, 0}, {2.2, 12, 12});
  const auto radii = RadiusDistribution::mono(0.5);
  // 0.25 is far below jamming; false rejections (or missed overlaps) would show here.
  const auto n = static_cast<std::size_t>(0.25 * s.box.volume() / (std::numbers::pi / 6.0));
  insert_random(s, n, radii, 0, ParticleMass::fixed(1.0), 13);
  EXPECT_EQ(s.particles.n_local(), n);
  EXPECT_EQ(count_overlaps(s), 0u);
}

TEST(Insertion, TooDenseGivesAClearErrorAndAddsNothing) {
  const auto radii = RadiusDistribution::mono(0.5);
  System s = cube_for(1000, radii, 0.6);
  InsertionOptions opt;
  opt.max_attempts_per_sphere = 2000;
  try {
    insert_random(s, 1000, radii, 0, ParticleMass::fixed(1.0), 3, opt);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("packing fraction 0.6 is too high"), std::string::npos) << what;
    EXPECT_NE(e.hint().find("larger region or box"), std::string::npos) << e.hint();
    EXPECT_NE(e.hint().find("fewer spheres"), std::string::npos) << e.hint();
    EXPECT_NE(e.hint().find("lattice"), std::string::npos);
    // "placed N of 1000 spheres": N must be the true count. The same seed replays the same
    // attempts, so N spheres go in, and the (N+1)-th is the one that failed.
    const auto at = what.find("placed ");
    ASSERT_NE(at, std::string::npos) << what;
    const std::size_t placed = std::stoul(what.substr(at + 7));
    EXPECT_NE(what.find(fmt::format("placed {} of 1000 spheres", placed)), std::string::npos)
        << what;
    EXPECT_GT(placed, 100u);
    EXPECT_LT(placed, 1000u);
    System replay = cube_for(1000, radii, 0.6);
    EXPECT_NO_THROW(insert_random(replay, placed, radii, 0, ParticleMass::fixed(1.0), 3, opt));
    EXPECT_EQ(replay.particles.n_local(), placed);
    System one_more = cube_for(1000, radii, 0.6);
    EXPECT_THROW(insert_random(one_more, placed + 1, radii, 0, ParticleMass::fixed(1.0), 3, opt),
                 Error);
  }
  EXPECT_EQ(s.particles.n_local(), 0u);
}

TEST(Insertion, RejectsBadInput) {
  System s;
  s.box = Box::cube(10.0);
  const auto mono = RadiusDistribution::mono(0.5);
  EXPECT_THROW(insert_random(s, 10, RadiusDistribution::mono(-1), 0, ParticleMass::fixed(1), 1),
               Error);
  EXPECT_THROW(insert_random(s, 10, mono, 0, ParticleMass::fixed(0), 1), Error);
  EXPECT_THROW(insert_random(s, 10, RadiusDistribution::bidisperse(0.5, 0.6, 1.5), 0,
                             ParticleMass::fixed(1), 1),
               Error);
  InsertionOptions opt;
  opt.region = InsertionRegion{{0, 0, 0}, {11, 5, 5}};  // outside the box
  EXPECT_THROW(insert_random(s, 10, mono, 0, ParticleMass::fixed(1), 1, opt), Error);
  opt.region = InsertionRegion{{0, 0, 0}, {0.8, 5, 5}};  // thinner than a sphere
  EXPECT_THROW(insert_random(s, 10, mono, 0, ParticleMass::fixed(1), 1, opt), Error);
  EXPECT_THROW(insert_random(s, 10, RadiusDistribution::mono(3.0), 0, ParticleMass::fixed(1), 1),
               Error);  // contact distance 6 > half the periodic box
  EXPECT_EQ(s.particles.n_local(), 0u);
  EXPECT_THROW(box_length_for_packing_fraction(10, 0.125, 1.2), Error);
  EXPECT_NEAR(box_length_for_packing_fraction(1000, 0.125, std::numbers::pi / 6.0), 10.0, 1e-12);
}

TEST(Insertion, HundredThousandSpheresAreFast) {
  const auto radii = RadiusDistribution::mono(0.5);
  System s = cube_for(100000, radii, 0.3);
  // Processor time, not wall time: a machine busy with other jobs must not fail this test.
  const std::clock_t c0 = std::clock();
  insert_random(s, 100000, radii, 0, ParticleMass::fixed(1.0), 21);
  const double cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  EXPECT_EQ(s.particles.n_local(), 100000u);
  RecordProperty("insert_cpu_seconds", std::to_string(cpu_seconds));
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // About 0.6 s on a loaded 2-core machine; the bound only catches an O(N^2) regression.
  EXPECT_LT(cpu_seconds, 3.0);
#endif
}
