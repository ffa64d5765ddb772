// The second virial coefficient of two rigid bodies of fused spheres whose spheres repel with
// the inverse-power pair (U = eps (sigma/r)^n - U(r_c), summed over the sphere pairs of the two
// bodies), averaged over orientations:
//   B2 = (1/2) Int d^3r < 1 - exp(-U(r, Omega_a, Omega_b) / kT) >_Omega.
// It gives a soft body an effective hard size — the hard cube (B2 = 5.5 a^3) or hard sphere
// (B2 = 2 pi d^3 / 3) with the same B2 — which is how a blackberry cube is compared with a hard
// polyhedral cube at equal effective size (validation/compare_shapes).
#pragma once
#include <cstdint>

#include "mesopart/bodies/shape.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"

namespace mesopart {

struct SecondVirialOptions {
  double kT = 1.0;
  /// Monte Carlo samples (separation uniform in a ball that holds every interacting
  /// configuration, relative orientation uniform); the error falls as 1/sqrt(samples).
  std::uint64_t samples = 200'000;
  std::uint64_t seed = 1;
};

struct SecondVirial {
  double b2 = 0.0;
  double standard_error = 0.0;  ///< of b2, from the sample variance (samples are independent)
  std::uint64_t samples = 0;
  double ball_radius = 0.0;  ///< separations beyond it cannot interact
};

/// B2 of bodies `a` and `b` (in their body frames, as the Shape builders give them) with the
/// pair `pair` between any sphere of a and any sphere of b. Sample k draws its separation and
/// b's orientation from CounterRng(seed, StreamId::shape_sampling, k, 2): the result does not
/// depend on anything else. Throws Error for empty shapes, kT <= 0, no samples or a pair with
/// no cut-off (the integral would not be bounded).
SecondVirial soft_body_second_virial(const Shape& a, const Shape& b,
                                     const InversePower::Params& pair,
                                     const SecondVirialOptions& options = {});

/// Edge of the hard cube with second virial coefficient b2: B2 = (1 + S R / V) V = 5.5 a^3
/// (Isihara-Hadwiger for a convex body: surface S = 6a^2, mean radius R = 3a/4).
double hard_cube_edge_with_second_virial(double b2);
/// Diameter of the hard sphere with second virial coefficient b2 = 2 pi d^3 / 3.
double hard_sphere_diameter_with_second_virial(double b2);

}  // namespace mesopart
