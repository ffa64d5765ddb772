#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesopart/fibres/excluded_volume.hpp"

namespace mesopart {
namespace {

constexpr double pi = std::numbers::pi;

TEST(ExcludedVolume, ClosedFormsOfSpheresAndIsotropicRods) {
  // Spheres of diameter d: a sphere of radius d.
  EXPECT_NEAR(spherocylinder_excluded_volume(0, 0, 2.0, 0.7), 4 * pi / 3 * 8, 1e-12);
  FibreRecipe rods;
  rods.diameter = 1.0;
  rods.lengths = LengthDistribution::fixed(10.0);  // l = 9
  // The (4 pi/3) D^3 + 2 pi D^2 l + (pi/2) D l^2 for isotropic rods.
  EXPECT_NEAR(mean_excluded_volume(rods, 0.0), 4 * pi / 3 + 2 * pi * 9 + pi / 2 * 81, 1e-10);
  // delta widens the core to D + delta.
  EXPECT_NEAR(mean_excluded_volume(rods, 0.5),
              4 * pi / 3 * 1.5 * 1.5 * 1.5 + 2 * pi * 2.25 * 9 + pi / 2 * 1.5 * 81, 1e-10);
  rods.orientations = OrientationDistribution::aligned();
  EXPECT_NEAR(mean_excluded_volume(rods, 0.0), 4 * pi / 3 + 2 * pi * 9, 1e-10);
}

TEST(ExcludedVolume, SampledMeanAgreesWithTheExactOnesWhereTheyExist) {
  FibreRecipe rods;
  rods.diameter = 1.0;
  rods.lengths = LengthDistribution::fixed(10.0);
  const double exact = mean_excluded_volume(rods, 0.0);
  // Maier-Saupe at S2 = 0 is the isotropic distribution, sampled instead of taken exact.
  rods.orientations = OrientationDistribution::maier_saupe(0.0);
  const double sampled = mean_excluded_volume(rods, 0.0, 200000, 3);
  // Only the l^2 term fluctuates: sd of |sin| is 0.22, so the mean's sd is 2 * 81 * 0.22 /
  // sqrt(2e5) = 0.08 in ~188: 5 sigma = 0.4.
  EXPECT_NEAR(sampled, exact, 0.4);
  // Uniform lengths, independent: <l1 l2> = <l>^2, so the exact value is the mean length's.
  rods.orientations = OrientationDistribution::isotropic();
  rods.lengths = LengthDistribution::uniform(5.0, 15.0);
  const double l = 9.0;
  const double expected = 4 * pi / 3 + 2 * pi * l + pi / 2 * l * l;
  EXPECT_NEAR(mean_excluded_volume(rods, 0.0, 200000, 4), expected, 1.0);  // ~6 sigma
  // Ordered axes exclude less.
  rods.lengths = LengthDistribution::fixed(10.0);
  rods.orientations = OrientationDistribution::maier_saupe(0.6);
  EXPECT_LT(mean_excluded_volume(rods, 0.0, 50000, 5), exact - 20);
}

}  // namespace
}  // namespace mesopart
