#include "mesopart/integrators/shardlow.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mesopart/core/error.hpp"

namespace mesopart {

ShardlowS1::ShardlowS1(DpdThermostat& thermostat) : thermostat_(&thermostat) {
  thermostat_->set_enabled(false);
}

void ShardlowS1::pair_sweep(System& system, const NeighborList& list) {
  ParticleData& p = system.particles;
  const PairTable<DpdThermostatParams>& table = thermostat_->params();
  const int ns = table.n_species();
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.species[i] < 0 || p.species[i] >= ns)
      throw Error(fmt::format("particle tag {} has species {}, but the dpd_thermostat table "
                              "has {} species",
                              p.tag[i], p.species[i], ns),
                  "integrator.shardlow");
  // Per species pair: gamma dt/2, sigma sqrt(dt)/2, 1/r_c, r_c^2 (0: no D or R), exponent.
  struct Constants {
    double half_gamma_dt = 0, half_sigma_sqrt_dt = 0, inv_rcut = 1, rcut2 = 0, exponent = 1;
  };
  const double dt = system.dt;
  std::vector<Constants> constants(static_cast<std::size_t>(ns * ns));
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) {
      const DpdThermostatParams& c = table(a, b);
      Constants& k = constants[static_cast<std::size_t>(a * ns + b)];
      k.half_gamma_dt = 0.5 * c.gamma * dt;
      k.half_sigma_sqrt_dt = 0.5 * std::sqrt(2.0 * c.gamma * c.kT) * std::sqrt(dt);
      k.inv_rcut = 1.0 / c.rcut;
      k.rcut2 = c.gamma > 0 ? c.rcut * c.rcut : 0.0;
      k.exponent = c.exponent;
    }

  const std::size_t nl = p.n_local();
  const bool half = list.storage() == NeighborStorage::half;
  const Vec3 lengths = system.box.lengths();
  // The number of the step being made, as that step's force evaluation sees it (the clock
  // moves before the forces), so a pair gets the theta DpdThermostat would give it.
  const std::uint64_t seed = system.seed, step = system.step + 1;
  // Serial on purpose: pairs sharing a particle must be updated one after the other, in one
  // fixed order, for the splitting to be exact and the run reproducible.
  for (std::size_t i = 0; i < list.rows(); ++i) {
    const Constants* row = constants.data() + p.species[i] * ns;
    for (const std::uint32_t j : list.neighbors(i)) {
      const bool ghost = j >= nl;
      const std::size_t s = ghost ? p.ghost_source[j - nl] : j;
      // A full list holds each pair in both rows: take it from the lower index only.
      if (s == i || (!half && s < i)) continue;
      // The ghost's position from its source (the locals may have moved since the ghosts
      // were last updated, e.g. by a barostat), as SerialComm::update_ghosts computes it.
      Vec3 xj = p.x[s];
      if (ghost) {
        const GhostShift& sh = p.ghost_shift[j - nl];
        xj = p.x[s] + Vec3{sh[0] * lengths.x, sh[1] * lengths.y, sh[2] * lengths.z};
      }
      const Vec3 d = p.x[i] - xj;
      const double r2 = norm2(d);
      const Constants& c = row[p.species[s]];
      if (!(r2 < c.rcut2) || r2 == 0.0) continue;
      const double r = std::sqrt(r2);
      const Vec3 e = d * (1.0 / r);
      const double one_minus = 1.0 - r * c.inv_rcut;
      const double w_r = c.exponent == 1.0 ? one_minus : std::pow(one_minus, c.exponent);
      const double g = c.half_gamma_dt * w_r * w_r;
      const double random_half =
          c.half_sigma_sqrt_dt * w_r * DpdThermostat::pair_random(seed, step, p.tag[i], p.tag[s]);
      const double inv_mi = 1.0 / p.mass[i], inv_mj = 1.0 / p.mass[s];
      // First half step: explicit in the friction.
      double impulse = random_half - g * dot(e, p.v[i] - p.v[s]);
      p.v[i] += e * (impulse * inv_mi);
      p.v[s] -= e * (impulse * inv_mj);
      // Second half step: implicit in the friction (u' after the step), solved exactly
      // for the pair, so it stays stable when gamma dt is large.
      impulse = (random_half - g * dot(e, p.v[i] - p.v[s])) / (1.0 + g * (inv_mi + inv_mj));
      p.v[i] += e * (impulse * inv_mi);
      p.v[s] -= e * (impulse * inv_mj);
    }
  }
}

}  // namespace mesopart
