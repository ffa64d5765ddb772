// Spatial sorting for cache locality: a permutation of the local particles that visits grid
// cells along a Morton (Z-order) curve, so particles close in space end up close in memory
// and the neighbour loops read nearby cache lines. Apply it with ParticleData::permute_local
// (no ghosts may exist then; rebuild ghosts and neighbour lists afterwards).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// Morton (Z-order) key of a cell: the low 21 bits of the three coordinates interleaved.
std::uint64_t morton_key(const std::array<std::uint32_t, 3>& cell);

/// New order of the locals: new index k holds old index order[k]. Cells of side >= cell_size
/// (at most 2^21 per axis) are ordered along a Morton curve; inside a cell the particles keep
/// their old relative order, so the result is deterministic. Positions outside the box are
/// wrapped on periodic axes and clamped to the edge cells on bounded ones.
std::vector<std::uint32_t> spatial_sort_order(const ParticleData& p, const Box& box,
                                              double cell_size);

/// Convenience: computes the order and applies it to p.
void spatial_sort(ParticleData& p, const Box& box, double cell_size);

}  // namespace mesopart
