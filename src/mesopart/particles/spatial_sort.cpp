#include "mesopart/particles/spatial_sort.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr int kMortonBits = 21;  // 3 x 21 bits fit one 64-bit key

// Spreads the low 21 bits of v so that two zero bits follow each one.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::uint64_t morton_key(const std::array<std::uint32_t, 3>& c) {
  return spread_bits(c[0]) | spread_bits(c[1]) << 1 | spread_bits(c[2]) << 2;
}

std::vector<std::uint32_t> spatial_sort_order(const ParticleData& p, const Box& box,
                                              double cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size))
    throw Error(fmt::format("spatial sort cell size {} must be positive", cell_size),
                "spatial sort");
  std::array<std::uint32_t, 3> dims{};
  Vec3 inv_size;
  for (int d = 0; d < 3; ++d) {
    const double cells = std::clamp(std::floor(box.length(d) / cell_size), 1.0,
                                    static_cast<double>(1u << kMortonBits));
    dims[d] = static_cast<std::uint32_t>(cells);
    inv_size[d] = cells / box.length(d);
  }
  const std::size_t n = p.n_local();
  // (key, old index) pairs: sorting them orders by cell and, within a cell, by old index.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::uint32_t, 3> c{};
    for (int d = 0; d < 3; ++d) {
      double u = p.x[i][d] - box.lo()[d];
      if (box.periodic(d)) u -= box.length(d) * std::floor(u / box.length(d));
      double k = std::floor(u * inv_size[d]);
      if (!std::isfinite(k)) k = 0.0;  // a NaN position must not make an invalid index
      c[d] = static_cast<std::uint32_t>(std::clamp(k, 0.0, static_cast<double>(dims[d] - 1)));
    }
    keyed[i] = {morton_key(c), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

void spatial_sort(ParticleData& p, const Box& box, double cell_size) {
  p.permute_local(spatial_sort_order(p, box, cell_size));
}

}  // namespace mesopart
