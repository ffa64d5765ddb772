#include "mesopart/particles/velocities.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/kinetic.hpp"

namespace mesopart {

void assign_maxwell_boltzmann(ParticleData& p, double kT, std::uint64_t seed, int constrained_dof) {
  if (!(kT >= 0.0) || !std::isfinite(kT))
    throw Error(fmt::format("temperature kT = {} must be zero or positive", kT),
                "initial velocities");
  const std::size_t n = p.n_local();
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.mass[i] > 0.0))
      throw Error(fmt::format("particle with tag {} has mass {}; Maxwell-Boltzmann velocities "
                              "need positive masses",
                              p.tag[i], p.mass[i]),
                  "initial velocities");
  if (kT == 0.0) {
    std::fill(p.v.begin(), p.v.begin() + static_cast<std::ptrdiff_t>(n), Vec3{});
    return;
  }
  const long dof = translational_dof(p, constrained_dof);
  if (dof == 0)
    throw Error(fmt::format("cannot set a temperature: {} particle(s) with {} constrained degrees "
                            "of freedom leave none to carry kinetic energy",
                            n, constrained_dof),
                "initial velocities", "add particles or lower constrained_dof");

  for (std::size_t i = 0; i < n; ++i) {
    CounterRng rng(seed, StreamId::initial_velocities, 0, static_cast<std::uint64_t>(p.tag[i]));
    const double sigma = std::sqrt(kT / p.mass[i]);
    const double vx = rng.normal();
    const double vy = rng.normal();
    const double vz = rng.normal();
    p.v[i] = sigma * Vec3{vx, vy, vz};
  }

  // Sums in tag order: the same particles give the same bits in any array order.
  std::vector<std::uint32_t> by_tag(n);
  std::iota(by_tag.begin(), by_tag.end(), 0u);
  std::sort(by_tag.begin(), by_tag.end(),
            [&](std::uint32_t a, std::uint32_t b) { return p.tag[a] < p.tag[b]; });
  const double mass = block_sum<double>(n, [&](std::size_t k) { return p.mass[by_tag[k]]; });
  const Vec3 momentum = block_sum<Vec3>(n, [&](std::size_t k) {
    const std::uint32_t i = by_tag[k];
    return p.mass[i] * p.v[i];
  });
  const Vec3 v_cm = momentum / mass;
  for (std::size_t i = 0; i < n; ++i) p.v[i] -= v_cm;

  const double twice_ke = block_sum<double>(n, [&](std::size_t k) {
    const std::uint32_t i = by_tag[k];
    return p.mass[i] * norm2(p.v[i]);
  });
  if (!(twice_ke > 0.0))
    throw Error(
        "the drawn velocities have no kinetic energy after removing the centre-of-mass "
        "motion",
        "initial velocities", "use more than one particle");
  const double scale = std::sqrt(kT * static_cast<double>(dof) / twice_ke);
  for (std::size_t i = 0; i < n; ++i) p.v[i] *= scale;
}

}  // namespace mesopart
