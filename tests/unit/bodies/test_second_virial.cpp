// soft_body_second_virial: the Monte Carlo B2 of two fused-sphere bodies against the exact B2 of
// two inverse-power spheres, B2 = (2 pi / 3) sigma^3 Gamma(1 - 3/n) at kT = eps, its hard limit,
// reproducibility from the seed, and the blackberry cube's effective hard-cube edge lying
// between its parent cube and its full extent.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesopart/bodies/second_virial.hpp"
#include "mesopart/core/error.hpp"

using namespace mesopart;

namespace {

double soft_sphere_b2(double sigma, double n, double kT_over_eps) {
  // B2 = (2 pi/3) sigma^3 (eps/kT)^(3/n) Gamma(1 - 3/n) for U = eps (sigma/r)^n.
  return 2.0 * std::numbers::pi / 3.0 * sigma * sigma * sigma *
         std::pow(1.0 / kT_over_eps, 3.0 / n) * std::tgamma(1.0 - 3.0 / n);
}

}  // namespace

TEST(SecondVirial, TwoInversePowerSpheresMatchTheExactIntegral) {
  const Shape s = single_sphere(0.5, 1.0);
  for (const double n : {12.0, 25.0}) {
    for (const double kT : {1.0, 2.0}) {
      // Unshifted and cut where U < 3e-4 eps: the missing tail is < 0.1% of B2.
      const auto pair = InversePower::make(1.0, 1.0, n, n < 20 ? 2.0 : 1.4, false);
      const SecondVirial b = soft_body_second_virial(s, s, pair, {.kT = kT, .samples = 200'000});
      const double exact = soft_sphere_b2(1.0, n, kT);
      EXPECT_NEAR(b.b2, exact, 4 * b.standard_error) << "n " << n << " kT " << kT;
      EXPECT_LT(b.standard_error, 0.01 * exact);
    }
  }
}

TEST(SecondVirial, SteepPowerTendsToTheHardSphereValue) {
  const Shape s = single_sphere(0.5, 1.0);
  const SecondVirial b =
      soft_body_second_virial(s, s, InversePower::make(1.0, 1.0, 400, 1.2, true), {});
  const double hard = 2.0 * std::numbers::pi / 3.0;
  EXPECT_NEAR(b.b2, hard * std::tgamma(1 - 3.0 / 400), 4 * b.standard_error);
  EXPECT_NEAR(hard_sphere_diameter_with_second_virial(b.b2), 1.0, 0.01);
}

TEST(SecondVirial, IsReproducibleFromTheSeedAndSymmetric) {
  const Shape cube = cube_of_spheres(2, 1.0, 1.0);
  const Shape rod = rod_of_spheres(3, 0.5, 0.5, 1.0);
  const double sigma = 2 * cube.spheres[0].radius;
  const auto pair = InversePower::make(1.0, sigma, 25, 1.5 * sigma);
  const SecondVirialOptions opt{.samples = 20'000, .seed = 9};
  const SecondVirial a = soft_body_second_virial(cube, rod, pair, opt);
  EXPECT_EQ(a.b2, soft_body_second_virial(cube, rod, pair, opt).b2);
  EXPECT_NE(a.b2, soft_body_second_virial(cube, rod, pair, {.samples = 20'000, .seed = 10}).b2);
  // B2(a, b) = B2(b, a): two estimates of one number.
  const SecondVirial b = soft_body_second_virial(rod, cube, pair, opt);
  EXPECT_NEAR(a.b2, b.b2, 4 * std::hypot(a.standard_error, b.standard_error));
}

TEST(SecondVirial, BlackberryCubeLiesBetweenItsParentCubeAndItsFullExtent) {
  // The paper's cube of 27 spheres, sigma = 2 r_c, at kT = eps: its effective hard-cube edge
  // exceeds the parent edge 1 (spheres of two cubes stop ~2 r_c apart, so faces stop 2 N r_c
  // apart) but stays below the full extent 2 N r_c = 1.146 (the rounded edges and corners
  // exclude less than a cube's).
  const Shape cube = cube_of_spheres(3, 1.0, 1.0);
  const double r_c = cube.spheres[0].radius;
  const SecondVirial b = soft_body_second_virial(
      cube, cube, InversePower::make(1.0, 2 * r_c, 25, 3 * r_c), {.samples = 50'000});
  const double edge = hard_cube_edge_with_second_virial(b.b2);
  EXPECT_GT(edge, 1.02);
  EXPECT_LT(edge, 6 * r_c);
  EXPECT_LT(b.standard_error, 0.01 * b.b2);
}

TEST(SecondVirial, RefusesUnboundedPairsAndNoSamples) {
  const Shape s = single_sphere(0.5, 1.0);
  EXPECT_THROW(soft_body_second_virial(s, s, InversePower::make(1, 1, 12, 0.0)), Error);
  EXPECT_THROW(soft_body_second_virial(s, s, InversePower::make(1, 1, 12, 2.0), {.samples = 0}),
               Error);
  EXPECT_THROW(soft_body_second_virial(s, s, InversePower::make(1, 1, 12, 2.0), {.kT = 0}), Error);
}
