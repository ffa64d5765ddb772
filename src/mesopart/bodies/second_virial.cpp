#include "mesopart/bodies/second_virial.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/random.hpp"

namespace mesopart {

namespace {

double bounding_radius(const Shape& s) {
  double r = 0.0;
  for (const ShapeSphere& sp : s.spheres) r = std::max(r, norm(sp.offset));
  return r;
}

/// Beyond this U/kT the Boltzmann factor is below 2e-22: 1 - exp(-U/kT) is 1 in double.
constexpr double kSaturatedEnergy = 50.0;

}  // namespace

SecondVirial soft_body_second_virial(const Shape& a, const Shape& b,
                                     const InversePower::Params& pair,
                                     const SecondVirialOptions& options) {
  if (a.spheres.empty() || b.spheres.empty())
    throw Error("the second virial coefficient needs two shapes with spheres", "second virial");
  if (!(options.kT > 0) || options.samples == 0)
    throw Error("the second virial coefficient needs kT > 0 and at least one sample",
                "second virial");
  if (!(pair.rcut > 0) || !std::isfinite(pair.rcut))
    throw Error("the second virial coefficient needs a pair with a finite cut-off", "second virial",
                "give the pair a cutoff (U beyond it is taken as 0)");
  const double reach_b = bounding_radius(b) + pair.rcut;
  const double ball = bounding_radius(a) + reach_b;
  const double ball_volume = 4.0 / 3.0 * std::numbers::pi * ball * ball * ball;
  const double u_stop = kSaturatedEnergy * options.kT;

  std::vector<Vec3> xb(b.spheres.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::uint64_t k = 0; k < options.samples; ++k) {
    CounterRng rng(options.seed, StreamId::shape_sampling, k, 2);
    // Separation uniform in the ball: radius ball u^(1/3), direction uniform on the sphere.
    const double radius = ball * std::cbrt(rng.uniform());
    const double cos_theta = 2.0 * rng.uniform() - 1.0;
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    const Vec3 r{radius * sin_theta * std::cos(phi), radius * sin_theta * std::sin(phi),
                 radius * cos_theta};
    // b's orientation uniform (Shoemake): a's stays in its body frame, so the relative
    // orientation is uniform too.
    const double u1 = rng.uniform(), u2 = 2.0 * std::numbers::pi * rng.uniform(),
                 u3 = 2.0 * std::numbers::pi * rng.uniform();
    const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
    const Quat q{s1 * std::sin(u2), s1 * std::cos(u2), s2 * std::sin(u3), s2 * std::cos(u3)};
    for (std::size_t j = 0; j < xb.size(); ++j) xb[j] = r + rotate(q, b.spheres[j].offset);

    double energy = 0.0;
    for (const ShapeSphere& sa : a.spheres) {
      // A sphere of a farther than reach_b from b's centre meets none of b's spheres.
      if (norm2(sa.offset - r) >= reach_b * reach_b) continue;
      for (const Vec3& x : xb) {
        double f_over_r = 0.0, u = 0.0;
        if (InversePower::evaluate(norm2(sa.offset - x), pair, f_over_r, u)) energy += u;
      }
      if (energy > u_stop) break;
    }
    const double f = energy > u_stop ? 1.0 : -std::expm1(-energy / options.kT);
    sum += f;
    sum2 += f * f;
  }
  const auto n = static_cast<double>(options.samples);
  const double mean = sum / n;
  const double variance = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
  SecondVirial result;
  result.b2 = 0.5 * ball_volume * mean;
  result.standard_error = 0.5 * ball_volume * std::sqrt(variance / n);
  result.samples = options.samples;
  result.ball_radius = ball;
  return result;
}

double hard_cube_edge_with_second_virial(double b2) {
  return std::cbrt(b2 / 5.5);
}

double hard_sphere_diameter_with_second_virial(double b2) {
  return std::cbrt(3.0 * b2 / (2.0 * std::numbers::pi));
}

}  // namespace mesopart
