#include <gtest/gtest.h>

#include "mesopart/core/box.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"

using namespace mesopart;

TEST(Box, WrapAndUnwrapRoundTrip) {
  const Box box({-1.0, 0.0, 2.0}, {3.0, 5.0, 4.0}, {true, true, false});
  CounterRng rng(7, StreamId::lattice_jitter, 0);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 u{-20 + 40 * rng.uniform(), -20 + 40 * rng.uniform(), 2.0 + 2.0 * rng.uniform()};
    Vec3 x = u;
    Image img{0, 0, 0};
    box.wrap(x, img);
    EXPECT_GE(x.x, box.lo().x);
    EXPECT_LT(x.x, box.hi().x);
    EXPECT_GE(x.y, box.lo().y);
    EXPECT_LT(x.y, box.hi().y);
    EXPECT_EQ(x.z, u.z);  // bounded axis untouched
    EXPECT_EQ(img[2], 0);
    const Vec3 back = box.unwrap(x, img);
    EXPECT_NEAR(back.x, u.x, 1e-12);
    EXPECT_NEAR(back.y, u.y, 1e-12);
  }
}

TEST(Box, MinimumImage) {
  const Box box = Box::cube(10.0);
  const Vec3 d = box.min_image({9.0, -6.0, 4.9});
  EXPECT_DOUBLE_EQ(d.x, -1.0);
  EXPECT_DOUBLE_EQ(d.y, 4.0);
  EXPECT_DOUBLE_EQ(d.z, 4.9);
}

TEST(Box, SetLengthsKeepsCentre) {
  Box box = Box::cube(10.0);
  box.set_lengths({12.0, 8.0, 10.0});
  EXPECT_DOUBLE_EQ(box.lo().x, -1.0);
  EXPECT_DOUBLE_EQ(box.hi().y, 9.0);
  EXPECT_DOUBLE_EQ(box.volume(), 960.0);
}

TEST(Box, RejectsInvertedBounds) {
  EXPECT_THROW(Box({0, 0, 0}, {1, -1, 1}), Error);
}

TEST(CounterRng, SameKeySameNumbersAndUnitVariance) {
  CounterRng a(42, StreamId::dpd_pair_force, 10, 3, 4), b(42, StreamId::dpd_pair_force, 10, 3, 4);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.next_u64(), b.next_u64());
  CounterRng c(42, StreamId::dpd_pair_force, 11, 3, 4);
  EXPECT_NE(CounterRng(42, StreamId::dpd_pair_force, 10, 3, 4).next_u64(), c.next_u64());
  double s = 0, s2 = 0, g = 0, g2 = 0;
  const int n = 200000;
  CounterRng r(1, StreamId::langevin, 0);
  for (int k = 0; k < n; ++k) {
    const double u = r.uniform_unit_variance();
    s += u;
    s2 += u * u;
    const double z = r.normal();
    g += z;
    g2 += z * z;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(g / n, 0.0, 0.01);
  EXPECT_NEAR(g2 / n, 1.0, 0.01);
}
