#include "mesopart/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "mesopart/core/error.hpp"

namespace mesopart {

void CellGrid::layout(const Box& box, double min_cell, double margin, std::size_t n) {
  if (!(min_cell > 0)) throw Error("cell size must be positive", "CellGrid");
  // Cap the cell count so a tiny cut-off in a huge box cannot exhaust memory, and coarsen a
  // dilute grid uniformly so the cell count stays O(n) (cells may then exceed min_cell).
  std::array<double, 3> per_axis{};
  for (int d = 0; d < 3; ++d)
    per_axis[d] = std::clamp(std::floor(box.length(d) / min_cell), 1.0, 1.0e6);
  const double budget = 2.0 * static_cast<double>(n) + 1000.0;
  const double total = per_axis[0] * per_axis[1] * per_axis[2];
  const double shrink = total > budget ? std::cbrt(total / budget) : 1.0;
  for (int d = 0; d < 3; ++d) {
    const int k = std::max(1, static_cast<int>(per_axis[d] / shrink));
    const double size = box.length(d) / k;
    // One whole cell more than the margin needs: an image whose source sits at the margin's
    // edge, rounded one cell up, still lands inside the grid.
    const int g = box.periodic(d) && margin > 0 ? static_cast<int>(std::floor(margin / size)) + 1
                                                 : 0;
    inside_[d] = k;
    margin_cells_[d] = g;
    dims_[d] = k + 2 * g;
    origin_[d] = box.lo()[d] - g * size;
    inv_size_[d] = 1.0 / size;
  }
}

void CellGrid::sort_into_cells(std::size_t n) {
  const auto n_cells_total = static_cast<std::size_t>(n_cells());
  start_.assign(n_cells_total + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start_[static_cast<std::size_t>(particle_cell_[i]) + 1];
  for (std::size_t c = 0; c < n_cells_total; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  rank_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = fill[static_cast<std::size_t>(particle_cell_[i])]++;
    order_[k] = static_cast<std::uint32_t>(i);
    rank_[i] = k;
  }
}

void CellGrid::build(const std::vector<Vec3>& positions, std::size_t n, const Box& box,
                     double min_cell, double margin) {
  layout(box, min_cell, margin, n);
  particle_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) particle_cell_[i] = cell_of(positions[i]);
  sort_into_cells(n);
}

void CellGrid::build_with_images(const ParticleData& p, const Box& box, double min_cell,
                                 double margin) {
  const std::size_t nl = p.n_local();
  const std::size_t nt = p.n_total();
  layout(box, min_cell, margin, nt);
  particle_cell_.resize(nt);
  std::vector<std::array<int, 3>> local_coords(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    auto c = coords(p.x[i]);
    // A wrapped local lies in [lo, hi); rounding may still put it one cell beyond.
    for (int d = 0; d < 3; ++d)
      if (box.periodic(d))
        c[d] = std::clamp(c[d], margin_cells_[d], margin_cells_[d] + inside_[d] - 1);
    local_coords[i] = c;
    particle_cell_[i] = cell_index(c[0], c[1], c[2]);
  }
  for (std::size_t g = 0; g < nt - nl; ++g) {
    auto c = local_coords[p.ghost_source[g]];
    const GhostShift& s = p.ghost_shift[g];
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(c[d] + s[d] * inside_[d], 0, dims_[d] - 1);
    particle_cell_[nl + g] = cell_index(c[0], c[1], c[2]);
  }
  sort_into_cells(nt);
}

}  // namespace mesopart
