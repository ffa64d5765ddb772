// all_pairs: the O(N^2) oracle that the neighbour list is tested against. Returns every
// physical pair (tag_i < tag_j) within `cutoff(i, j)` under the minimum-image convention,
// as sorted (tag, tag) pairs.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

template <class Cutoff>
std::vector<std::pair<std::int64_t, std::int64_t>> all_pairs(const ParticleData& p,
                                                             const Box& box, Cutoff cutoff) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::size_t j = i + 1; j < p.n_local(); ++j) {
      const double rc = cutoff(i, j);
      if (norm2(box.min_image(p.x[i] - p.x[j])) < rc * rc)
        out.emplace_back(std::min(p.tag[i], p.tag[j]), std::max(p.tag[i], p.tag[j]));
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace mesopart
