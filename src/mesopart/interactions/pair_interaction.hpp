// PairInteraction<Kernel>: the one driver for central pair potentials. A Kernel is a small
// struct (HOOMD's evaluator idea) with a nested Params, a static `name`, and
//   static bool evaluate(double r2, const Params&, double& force_over_r, double& energy)
// returning false beyond the cut-off. The driver loops over the neighbour list; with a full
// list each row is summed by one thread in list order, so forces are identical for any
// thread count, and energy/virial use fixed-block sums for the same reason.
#pragma once
#include "mesopart/core/parallel.hpp"
#include <algorithm>
#include <concepts>
#include <type_traits>
#include <utility>
#include <vector>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/interactions/interaction.hpp"
#include "mesopart/interactions/row_sums.hpp"

namespace mesopart {

/// A kernel with compile-time variants: `variant(table, count)` picks one from the parameter
/// table once per evaluation, and `evaluate_variant<V>` is the law specialised for it.
template <class Kernel>
concept KernelWithVariants = requires(const typename Kernel::Params* p, double r2, double& x) {
  { Kernel::variant(p, std::size_t{}) } -> std::convertible_to<int>;
  { Kernel::template evaluate_variant<0>(r2, *p, x, x) } -> std::convertible_to<bool>;
};

template <class Kernel>
class PairInteraction final : public Interaction {
 public:
  using Params = typename Kernel::Params;

  explicit PairInteraction(PairTable<Params> params) : params_(std::move(params)) {}

  std::string name() const override { return Kernel::name; }
  double cutoff(int i, int j) const override { return params_(i, j).rcut; }
  const PairTable<Params>& params() const { return params_; }

  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override {
    if (list.storage() == NeighborStorage::full) {
      compute_full(system.particles, list, flags, tally);
      return;
    }
    if constexpr (KernelWithVariants<Kernel>) {
      const auto count = static_cast<std::size_t>(params_.n_species() * params_.n_species());
      dispatch_half(Kernel::variant(&params_(0, 0), count), system.particles, list, flags, tally,
                    Kernel::kVariants);
    } else {
      compute_half<0>(system.particles, list, flags, tally);
    }
  }

  /// Energy of one pair at squared distance r2 (for tests and diagnostics).
  double pair_energy(int si, int sj, double r2) const {
    double fr = 0, e = 0;
    return Kernel::evaluate(r2, params_(si, sj), fr, e) ? e : 0.0;
  }

 private:
  void compute_full(ParticleData& p, const NeighborList& list, const ForceFlags& flags,
                    ForceTally& tally) const {
    const std::size_t n = p.n_local();
    const int ns = params_.n_species();
    const Params* table = &params_(0, 0);
    const Vec3* x = p.x.data();
    const int* species = p.species.data();
    Vec3* f = p.f.data();
    const auto& offsets = list.offsets();
    const std::uint32_t* nbr = list.flat().data();

    auto row = [&](std::size_t i, double* energy, Mat3* virial) {
      const Vec3 xi = x[i];
      const Params* row_params = table + species[i] * ns;
      Vec3 fi{};
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const Vec3 d = xi - x[j];
        const double r2 = norm2(d);
        double fr = 0.0, e = 0.0;
        if (!Kernel::evaluate(r2, row_params[species[j]], fr, e)) continue;
        fi += d * fr;
        if (energy) *energy += 0.5 * e;
        if (virial) virial->add_outer(d, d * (0.5 * fr));
      }
      f[i] += fi;
    };

    if (!flags.energy && !flags.virial) {
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
      for (std::size_t i = 0; i < n; ++i) row(i, nullptr, nullptr);
      return;
    }
    const ForceTally t = block_sum<ForceTally>(n, [&](std::size_t i) {
      ForceTally local;
      row(i, flags.energy ? &local.energy : nullptr, flags.virial ? &local.virial : nullptr);
      return local;
    });
    tally += t;
  }

  /// Runs compute_half with the variant `v` fixed at compile time (0 = the general law).
  template <std::size_t M>
  void dispatch_half(int v, ParticleData& p, const NeighborList& list, const ForceFlags& flags,
                     ForceTally& tally, const int (&variants)[M]) const {
    dispatch_impl(v, p, list, flags, tally, std::make_index_sequence<M>{}, variants);
  }
  template <std::size_t M, std::size_t... I>
  void dispatch_impl(int v, ParticleData& p, const NeighborList& list, const ForceFlags& flags,
                     ForceTally& tally, std::index_sequence<I...>, const int (&)[M]) const {
    const bool done = ((v == Kernel::kVariants[I]
                            ? (compute_half<Kernel::kVariants[I]>(p, list, flags, tally), true)
                            : false) ||
                       ...);
    if (!done) compute_half<0>(p, list, flags, tally);
  }

  template <int Variant>
  void compute_half(ParticleData& p, const NeighborList& list, const ForceFlags& flags,
                    ForceTally& tally) const {
    // Newton's third law: each pair once, the force added to i and subtracted from j. The
    // phased layer schedule keeps the writes to j race-free and their order fixed.
    const int ns = params_.n_species();
    const Params* table = &params_(0, 0);
    const Vec3* x = p.x.data();
    const int* species = p.species.data();
    Vec3* f = p.f.data();
    const auto& offsets = list.offsets();
    const std::uint32_t* nbr = list.flat().data();
    sum_half_list_rows(list, flags, tally, [&](std::size_t i, auto with_tally, ForceTally* t) {
      const Vec3 xi = x[i];
      const Params* row_params = table + species[i] * ns;
      Vec3 fi{};
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const Vec3 d = xi - x[j];
        const double r2 = norm2(d);
        double fr = 0.0, e = 0.0;
        if (!evaluate<Variant>(r2, row_params[species[j]], fr, e)) continue;
        const Vec3 fij = d * fr;
        fi += fij;
        f[j] -= fij;
        if constexpr (decltype(with_tally)::value) {
          t->energy += e;
          t->virial.add_outer(d, fij);
        }
      }
      f[i] += fi;
    });
  }

  template <int Variant>
  static bool evaluate(double r2, const Params& p, double& fr, double& e) {
    if constexpr (KernelWithVariants<Kernel>)
      return Kernel::template evaluate_variant<Variant>(r2, p, fr, e);
    else
      return Kernel::evaluate(r2, p, fr, e);
  }

  PairTable<Params> params_;
};

}  // namespace mesopart
