#include "mesopart/interactions/dpd_thermostat.hpp"

#include <fmt/format.h>

#include <cmath>
#include <type_traits>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/row_sums.hpp"

namespace mesopart {

DpdThermostat::DpdThermostat(PairTable<DpdThermostatParams> params) : params_(std::move(params)) {
  const int ns = params_.n_species();
  if (ns <= 0)
    throw Error("dpd_thermostat needs a parameter table for at least one species",
                "pair.dpd_thermostat");
  constants_.resize(static_cast<std::size_t>(ns * ns));
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < ns; ++j) {
      const DpdThermostatParams& p = params_(i, j);
      const std::string where = fmt::format("pair.dpd_thermostat (species {} {})", i, j);
      if (!(p.gamma >= 0) || !std::isfinite(p.gamma))
        throw Error(fmt::format("gamma = {} must be >= 0 and finite", p.gamma), where);
      if (!(p.kT >= 0) || !std::isfinite(p.kT))
        throw Error(fmt::format("kT = {} must be >= 0 and finite", p.kT), where);
      if (!(p.rcut > 0) || !std::isfinite(p.rcut))
        throw Error(fmt::format("cutoff r_c = {} must be > 0 and finite", p.rcut), where);
      if (!std::isfinite(p.a))
        throw Error(fmt::format("conservative amplitude a = {} must be finite", p.a), where);
      if (!(p.exponent >= 0) || !std::isfinite(p.exponent))
        throw Error(fmt::format("exponent s = {} must be >= 0 and finite", p.exponent), where,
                    "w_R = (1 - r/r_c)^s; s = 1 is Groot-Warren DPD");
      PairConstants& c = constants_[static_cast<std::size_t>(i * ns + j)];
      c.gamma = p.gamma;
      c.sigma = std::sqrt(2.0 * p.gamma * p.kT);
      c.inv_rcut = 1.0 / p.rcut;
      c.rcut2 = (p.gamma > 0 || p.a != 0) ? p.rcut * p.rcut : 0.0;
      c.exponent = p.exponent;
      c.a = p.a;
      c.half_a_rcut = 0.5 * p.a * p.rcut;
      if (p.exponent != 1.0) linear_weight_ = false;
      if (p.a != 0) conservative_ = true;
    }
}

double DpdThermostat::cutoff(int species_i, int species_j) const {
  const DpdThermostatParams& p = params_(species_i, species_j);
  return (p.gamma > 0 || p.a != 0) ? p.rcut : 0.0;
}

void DpdThermostat::compute(System& system, const NeighborList& list, const ForceFlags& flags,
                            ForceTally& tally) {
  if (!enabled_ && !conservative_) return;
  dispatch(enabled_, true, system, list, flags, tally);
}

void DpdThermostat::compute_without_random_for_benchmark(System& system, const NeighborList& list,
                                                         const ForceFlags& flags,
                                                         ForceTally& tally) {
  if (!enabled_ && !conservative_) return;
  dispatch(enabled_, false, system, list, flags, tally);
}

void DpdThermostat::dispatch(bool thermostat, bool with_random, System& system,
                             const NeighborList& list, const ForceFlags& flags,
                             ForceTally& tally) const {
  // Each combination is its own loop, so the hot loop carries no branch on the mode.
  auto weight = [&](auto thermo, auto random) {
    if (conservative_) {
      if (linear_weight_)
        compute_impl<thermo.value, random.value, true, true>(system, list, flags, tally);
      else
        compute_impl<thermo.value, random.value, false, true>(system, list, flags, tally);
    } else {
      if (linear_weight_)
        compute_impl<thermo.value, random.value, true, false>(system, list, flags, tally);
      else
        compute_impl<thermo.value, random.value, false, false>(system, list, flags, tally);
    }
  };
  if (!thermostat)
    compute_impl<false, false, true, true>(system, list, flags, tally);  // F^C alone
  else if (with_random)
    weight(std::true_type{}, std::true_type{});
  else
    weight(std::true_type{}, std::false_type{});
}

template <bool kThermostat, bool kWithRandom, bool kLinearWeight, bool kConservative>
void DpdThermostat::compute_impl(System& system, const NeighborList& list, const ForceFlags& flags,
                                 ForceTally& tally) const {
  ParticleData& p = system.particles;
  if (kThermostat && !(system.dt > 0))
    throw Error(fmt::format("dpd_thermostat needs a time step dt > 0 (got {})", system.dt),
                "run.dt");
  const int ns = params_.n_species();
  const PairConstants* table = constants_.data();
  const Vec3* x = p.x.data();
  const Vec3* v = p.v.data();
  const int* species = p.species.data();
  const std::int64_t* tag = p.tag.data();
  Vec3* f = p.f.data();
  const auto& offsets = list.offsets();
  const std::uint32_t* nbr = list.flat().data();
  const std::uint64_t seed = system.seed;
  const std::uint64_t step = system.step;
  const double inv_sqrt_dt = kThermostat ? 1.0 / std::sqrt(system.dt) : 0.0;
  const bool half = list.storage() == NeighborStorage::half;

  // The force of j on i for a listed pair (and its energy, from F^C only), or false when the
  // pair is out of range. d = x_i - x_j;
  //   F_ij = (a (1 - r/r_c) - gamma w_R^2 (r_hat . v_ij) + sigma w_R theta / sqrt(dt)) r_hat.
  auto pair_force = [&](std::size_t i, std::uint32_t j, const Vec3& xi, const Vec3& vi,
                        const PairConstants* row, Vec3& d, Vec3& fij, double& energy) {
    d = xi - x[j];
    const double r2 = norm2(d);
    const PairConstants& c = row[species[j]];
    if (!(r2 < c.rcut2) || r2 == 0.0) return false;
    const double inv_r = 1.0 / std::sqrt(r2);
    const double one_minus = 1.0 - r2 * inv_r * c.inv_rcut;
    double magnitude = 0.0;
    if constexpr (kConservative) {
      magnitude = c.a * one_minus;
      energy = c.half_a_rcut * one_minus * one_minus;
    }
    if constexpr (kThermostat) {
      double w_r;
      if constexpr (kLinearWeight)
        w_r = one_minus;
      else
        w_r = std::pow(one_minus, c.exponent);
      // r_hat . v_ij = d . v_ij / r; the magnitude is divided by r once more below.
      const double rv = dot(d, vi - v[j]) * inv_r;
      magnitude -= c.gamma * w_r * w_r * rv;
      if constexpr (kWithRandom)
        magnitude += c.sigma * w_r * inv_sqrt_dt * pair_random(seed, step, tag[i], tag[j]);
    }
    fij = d * (magnitude * inv_r);
    return true;
  };

  // D + R have no energy: without F^C an energy request needs no tally at all.
  ForceFlags wanted = flags;
  if (!kConservative) wanted.energy = false;
  if (half) {
    // Newton's third law: each pair once, added to i and subtracted from j; the phased layer
    // schedule keeps the writes to j race-free and their order fixed for any thread count.
    sum_half_list_rows(list, wanted, tally, [&](std::size_t i, auto with_tally, ForceTally* t) {
      const Vec3 xi = x[i], vi = v[i];
      const PairConstants* row_params = table + species[i] * ns;
      Vec3 fi{}, d, fij;
      double e = 0.0;
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        if (!pair_force(i, j, xi, vi, row_params, d, fij, e)) continue;
        fi += fij;
        f[j] -= fij;
        if constexpr (decltype(with_tally)::value) {
          if constexpr (kConservative) t->energy += e;
          t->virial.add_outer(d, fij);
        }
      }
      f[i] += fi;
    });
    return;
  }

  // Full list: every pair appears in both rows; each row sums only its own force, in list
  // order, and the pair's theta is the same from both sides (keyed by the sorted tags).
  sum_full_list_rows(p.n_local(), wanted, tally, [&](std::size_t i, ForceTally* t) {
    const Vec3 xi = x[i], vi = v[i];
    const PairConstants* row_params = table + species[i] * ns;
    Vec3 fi{}, d, fij;
    double e = 0.0;
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      if (!pair_force(i, nbr[k], xi, vi, row_params, d, fij, e)) continue;
      fi += fij;
      if (t) {
        if constexpr (kConservative) t->energy += 0.5 * e;
        t->virial.add_outer(d, fij * 0.5);
      }
    }
    f[i] += fi;
  });
}

}  // namespace mesopart
