#include "mesopart/fibres/excluded_volume.hpp"

#include <cmath>
#include <numbers>

#include "mesopart/core/random.hpp"

namespace mesopart {

double spherocylinder_excluded_volume(double l1, double l2, double d, double sin_gamma) {
  const double pi = std::numbers::pi;
  return 4.0 * pi / 3.0 * d * d * d + pi * d * d * (l1 + l2) + 2.0 * d * l1 * l2 * std::abs(sin_gamma);
}

double mean_excluded_volume(const FibreRecipe& recipe, double delta, std::uint64_t pairs,
                            std::uint64_t seed) {
  recipe.validate();
  const double d = recipe.diameter + delta;
  const bool fixed = recipe.lengths.kind == LengthDistribution::Kind::fixed;
  using Kind = OrientationDistribution::Kind;
  if (fixed && (recipe.orientations.kind == Kind::isotropic ||
                recipe.orientations.kind == Kind::aligned)) {
    const double l = recipe.lengths.length - recipe.diameter;
    const double sin_gamma = recipe.orientations.kind == Kind::isotropic ? std::numbers::pi / 4 : 0;
    return spherocylinder_excluded_volume(l, l, d, sin_gamma);
  }
  // Stream keyed apart from the generators' (realisation = ~0): the pairs are no fibres of any
  // generated set.
  double sum = 0.0;
  for (std::uint64_t k = 0; k < pairs; ++k) {
    CounterRng rng(seed, StreamId::fibre_generation, ~std::uint64_t{0}, k);
    const double l1 = recipe.lengths.sample(rng, recipe.diameter) - recipe.diameter;
    const double l2 = recipe.lengths.sample(rng, recipe.diameter) - recipe.diameter;
    const Vec3 u1 = recipe.orientations.sample(rng), u2 = recipe.orientations.sample(rng);
    sum += spherocylinder_excluded_volume(l1, l2, d, norm(cross(u1, u2)));
  }
  return sum / static_cast<double>(pairs);
}

}  // namespace mesopart
