// The two ways a pair loop walks a neighbour list and sums its energy and virial so that the
// result is bit-identical for any thread count: half lists by the phased z-layer schedule
// (one ForceTally per layer, added in layer order), full lists by fixed blocks of rows
// (block_sum). Shared by the pair interactions (DPD, granular); the per-pair work is the
// caller's `row`.
#pragma once
#include <cstddef>
#include <type_traits>
#include <vector>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/parallel.hpp"
#include "mesopart/interactions/interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"

namespace mesopart {

/// Adds the requested parts of `part` to `tally` (energy only with flags.energy, virial only
/// with flags.virial).
inline void add_requested(ForceTally& tally, const ForceTally& part, const ForceFlags& flags) {
  if (flags.energy) tally.energy += part.energy;
  if (flags.virial) tally.virial += part.virial;
}

/// Half list: calls row(i, with_tally, t) for every row in the phased layer schedule. Without
/// energy or virial, with_tally is std::false_type and t is null, so the row can drop its
/// tally code at compile time; otherwise std::true_type and t is its layer's tally.
template <class Row>
void sum_half_list_rows(const NeighborList& list, const ForceFlags& flags, ForceTally& tally,
                        Row&& row) {
  if (!flags.energy && !flags.virial) {
    for_each_row_in_phases(
        list, [&](std::size_t i, std::size_t) { row(i, std::false_type{}, nullptr); });
    return;
  }
  std::vector<ForceTally> layer_tally(list.n_layers());
  for_each_row_in_phases(list, [&](std::size_t i, std::size_t layer) {
    row(i, std::true_type{}, &layer_tally[layer]);
  });
  for (const ForceTally& t : layer_tally) add_requested(tally, t, flags);
}

/// Full list of `n` rows: calls row(i, t), each row writing only its own particle, in parallel
/// when there is no tally (t null) and in fixed blocks summed in order otherwise.
template <class Row>
void sum_full_list_rows(std::size_t n, const ForceFlags& flags, ForceTally& tally, Row&& row) {
  if (!flags.energy && !flags.virial) {
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
    for (std::size_t i = 0; i < n; ++i) row(i, static_cast<ForceTally*>(nullptr));
    return;
  }
  const ForceTally t = block_sum<ForceTally>(n, [&](std::size_t i) {
    ForceTally local;
    row(i, &local);
    return local;
  });
  add_requested(tally, t, flags);
}

}  // namespace mesopart
