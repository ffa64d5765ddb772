// DpdThermostat: the dissipative and random pair forces of DPD, pair_style "dpd_thermostat",
//   F^D = -gamma w_D(r) (r_hat . v_ij) r_hat,   F^R = sigma w_R(r) theta_ij dt^(-1/2) r_hat,
//   w_R = (1 - r/r_c)^s, w_D = w_R^2, sigma^2 = 2 gamma kT (fluctuation-dissipation), per
// species pair. Both are central and pairwise, so momentum is conserved and hydrodynamics
// survive; added on top of any conservative Interaction (DpdConservative, soft spheres, ...),
// or, with DpdThermostatParams::a != 0, with the Groot-Warren F^C fused into the same loop
// (one pass over the list instead of two).
//
// theta_ij: uniform on (-sqrt 3, sqrt 3) (zero mean, unit variance), not Gaussian. Over many
// steps only the first two moments of theta reach the dynamics (central limit), as Groot &
// Warren note and use; it costs one Philox block and a multiply, with no log/sqrt/sin of
// Box-Muller in the hot loop, and it is bounded, so no rare huge kick. It is keyed by
// (seed, StreamId::dpd_pair_force, step, min tag, max tag): both members of a pair, on any
// thread or rank, and Shardlow's pair sweep (pair_random) all see the same number.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/core/random.hpp"
#include "mesopart/interactions/interaction.hpp"

namespace mesopart {

struct DpdThermostatParams {
  double gamma = 0.0;     ///< friction coefficient (0: no D or R force for this pair)
  double kT = 1.0;        ///< thermostat temperature (energy units)
  double rcut = 1.0;      ///< r_c of the weight functions
  double exponent = 1.0;  ///< s in w_R = (1 - r/r_c)^s (1 = Groot-Warren)
  /// Optional Groot-Warren conservative amplitude a_ij, fused into the same pair loop:
  /// F^C = a (1 - r/r_c) r_hat, U = (a r_c / 2)(1 - r/r_c)^2, energy and virial included.
  /// 0 (the default) leaves F^C to a separate interaction (e.g. DpdConservative). Fusing
  /// saves the second pass over the list (distance, sqrt, loads) for pair style "dpd".
  double a = 0.0;
};

class DpdThermostat final : public Interaction {
 public:
  /// Throws Error for gamma < 0, kT < 0, r_c <= 0, exponent < 0 or non-finite values.
  explicit DpdThermostat(PairTable<DpdThermostatParams> params);

  std::string name() const override { return "dpd_thermostat"; }
  /// r_c per species pair where gamma > 0 or a != 0, else 0; unchanged while disabled
  /// (Shardlow still needs the pairs listed).
  double cutoff(int species_i, int species_j) const override;
  /// Adds F^D + F^R on every listed pair within r_c (half list: Newton III with the phased
  /// row schedule; full list: each row sums its own force). Bit-identical for any thread
  /// count. Reads p.v of locals and ghosts as they are (the integrator decides whether they
  /// are predicted velocities). Adds the D + R virial when flags.virial; no energy from
  /// D + R. With a != 0 also F^C, its energy (flags.energy) and virial. While disabled only
  /// F^C (if any) is applied.
  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override;

  const PairTable<DpdThermostatParams>& params() const { return params_; }
  /// Shardlow integrates D and R itself and switches them off (a fused F^C stays on).
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }

  /// One pair's theta (the same number compute() uses), for Shardlow and tests. Symmetric in
  /// the tags.
  static double pair_random(std::uint64_t seed, std::uint64_t step, std::int64_t tag_a,
                            std::int64_t tag_b) {
    const auto lo = static_cast<std::uint64_t>(tag_a < tag_b ? tag_a : tag_b);
    const auto hi = static_cast<std::uint64_t>(tag_a < tag_b ? tag_b : tag_a);
    return CounterRng(seed, StreamId::dpd_pair_force, step, lo, hi).uniform_unit_variance();
  }

  /// Benchmark-only: compute() without the random term (F^D alone, no Philox call), to
  /// measure the share of the pair loop spent on random numbers. Not a physical thermostat.
  void compute_without_random_for_benchmark(System& system, const NeighborList& list,
                                            const ForceFlags& flags, ForceTally& tally);

 private:
  /// Per-pair constants the loop uses (derived from params once, at construction).
  struct PairConstants {
    double gamma = 0.0;
    double sigma = 0.0;  ///< sqrt(2 gamma kT)
    double inv_rcut = 1.0;
    double rcut2 = 0.0;  ///< 0 where gamma = 0 and a = 0, so such pairs are skipped at once
    double exponent = 1.0;
    double a = 0.0;            ///< fused conservative amplitude
    double half_a_rcut = 0.0;  ///< a r_c / 2, the energy prefactor
  };

  template <bool kThermostat, bool kWithRandom, bool kLinearWeight, bool kConservative>
  void compute_impl(System& system, const NeighborList& list, const ForceFlags& flags,
                    ForceTally& tally) const;
  void dispatch(bool thermostat, bool with_random, System& system, const NeighborList& list,
                const ForceFlags& flags, ForceTally& tally) const;

  PairTable<DpdThermostatParams> params_;
  std::vector<PairConstants> constants_;  ///< n_species^2, row-major (i * n + j)
  bool linear_weight_ = true;             ///< every exponent is 1: no pow() in the loop
  bool conservative_ = false;             ///< some a != 0: F^C is fused into the loop
  bool enabled_ = true;
};

}  // namespace mesopart
