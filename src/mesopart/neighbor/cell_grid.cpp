#include "mesopart/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "mesopart/core/error.hpp"

namespace mesopart {

void CellGrid::build(const std::vector<Vec3>& positions, std::size_t n, const Box& box,
                     double min_cell, double margin) {
  if (!(min_cell > 0)) throw Error("cell size must be positive", "CellGrid");
  for (int d = 0; d < 3; ++d) {
    const double m = box.periodic(d) ? margin : 0.0;
    const double extent = box.length(d) + 2.0 * m;
    // Cap the cell count so a tiny cut-off in a huge box cannot exhaust memory.
    const double ideal = std::floor(extent / min_cell);
    const int k = static_cast<int>(std::clamp(ideal, 1.0, 1.0e6));
    dims_[d] = k;
    origin_[d] = box.lo()[d] - m;
    inv_size_[d] = k / extent;
  }
  // A tiny cut-off in a huge, dilute box would make far more cells than particles; coarsen
  // the grid uniformly so the cell count stays O(n) (cells may then exceed min_cell).
  const double budget = 2.0 * static_cast<double>(n) + 1000.0;
  const double total = static_cast<double>(dims_[0]) * dims_[1] * dims_[2];
  if (total > budget) {
    const double shrink = std::cbrt(total / budget);
    for (int d = 0; d < 3; ++d) {
      const double m = box.periodic(d) ? margin : 0.0;
      dims_[d] = std::max(1, static_cast<int>(dims_[d] / shrink));
      inv_size_[d] = dims_[d] / (box.length(d) + 2.0 * m);
    }
  }
  const auto n_cells_total = static_cast<std::size_t>(n_cells());
  start_.assign(n_cells_total + 1, 0);
  particle_cell_.resize(n);
  // Clamp in double before the cast: coords() casts first, which is undefined behaviour for a
  // stray far beyond a bounded wall ((p - origin) / size past INT_MAX). Same cell otherwise.
  auto clamped_cell = [this](const Vec3& p) {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      const double scaled = (p[d] - origin_[d]) * inv_size_[d];
      c[d] = scaled >= 0.0 ? (scaled < dims_[d] ? static_cast<int>(scaled) : dims_[d] - 1) : 0;
    }
    return cell_index(c[0], c[1], c[2]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int c = clamped_cell(positions[i]);
    particle_cell_[i] = c;
    ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < n_cells_total; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order_[fill[static_cast<std::size_t>(particle_cell_[i])]++] = static_cast<std::uint32_t>(i);
}

}  // namespace mesopart
