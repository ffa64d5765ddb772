#include "mesopart/interactions/gravity.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"

namespace mesopart {

Gravity::Gravity(Vec3 acceleration) : acceleration_(acceleration) {
  if (!std::isfinite(acceleration.x) || !std::isfinite(acceleration.y) ||
      !std::isfinite(acceleration.z))
    throw Error(fmt::format("acceleration ({}, {}, {}) is not finite", acceleration.x,
                            acceleration.y, acceleration.z),
                "gravity", "give g as a finite vector, e.g. [0, 0, -9.81]");
}

void Gravity::compute(System& system, const NeighborList&, const ForceFlags& flags,
                      ForceTally& tally) {
  ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  const Vec3 g = acceleration_;
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) p.f[i] += g * p.mass[i];
  if (!flags.energy) return;
  const Box& box = system.box;
  tally.energy += block_sum<double>(
      n, [&](std::size_t i) { return -p.mass[i] * dot(g, box.unwrap(p.x[i], p.image[i])); });
  // No virial: gravity is an external field.
}

}  // namespace mesopart
