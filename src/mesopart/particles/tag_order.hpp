// local_tag_order: the owned particles' array indices in increasing tag order. Writers of files
// that list particles by index (DL_POLY, LAMMPS data, H5MD) use it, since the storage order
// changes whenever the particles are sorted.
#pragma once
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

inline std::vector<std::size_t> local_tag_order(const ParticleData& p) {
  std::vector<std::size_t> order(p.n_local());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.tag[a] < p.tag[b]; });
  return order;
}

}  // namespace mesopart
