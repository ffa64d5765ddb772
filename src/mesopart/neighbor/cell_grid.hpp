// CellGrid: bins particles (locals and ghosts) into cubic-ish cells no smaller than a given
// edge. With cells of at least the interaction range plus skin a particle's neighbours lie in
// its own and the 26 adjacent cells; the neighbour list can also use finer cells with a
// stencil of the cells within range (NeighborList::set_cell_subdivision).
// The grid is commensurate with the box: each periodic axis holds a whole number of cells
// inside the box and whole cells cover the ghost margin beyond it, so a periodic image can be
// placed exactly whole boxes of cells away from its source (build_with_images) — what lets
// the half list decide a pair's owner by the cell offset alone. On bounded axes the grid
// covers the box and clamps strays into the edge cells. CSR storage: cell c holds particles
// order[start[c] .. start[c+1]), in index order.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// The distinct neighbour coordinates of cell coordinate c along one axis of n cells (c - 1,
/// c, c + 1): wrapped on a periodic axis (collapsing to fewer than 3 when n < 3), stopped at the
/// edges on a bounded one. For analyses that walk a grid with margin 0 and the minimum image
/// (RDF, coordination). Writes them to out and returns how many.
inline int axis_neighbours(int c, int n, bool periodic, std::array<int, 3>& out) {
  int count = 0;
  for (int offset = -1; offset <= 1; ++offset) {
    int k = c + offset;
    if (periodic) {
      k = (k + n) % n;
    } else if (k < 0 || k >= n) {
      continue;
    }
    bool seen = false;
    for (int m = 0; m < count; ++m) seen = seen || out[static_cast<std::size_t>(m)] == k;
    if (!seen) out[static_cast<std::size_t>(count++)] = k;
  }
  return count;
}

class CellGrid {
 public:
  /// Lays out the grid for `box` with cells of at least `min_cell` and a ghost margin `margin`
  /// on periodic axes, then bins positions[0..n) by position.
  void build(const std::vector<Vec3>& positions, std::size_t n, const Box& box, double min_cell,
             double margin);
  /// The same layout for locals and ghosts of p: locals by position, held in the cells inside
  /// the box on periodic axes; a ghost in its source's cell moved by shift x (cells per box)
  /// on each axis. Cell offsets are then exactly antisymmetric between a local-ghost pair and
  /// its mirror image pair, whatever the rounding of the image positions.
  void build_with_images(const ParticleData& p, const Box& box, double min_cell, double margin);

  int cells(int d) const { return dims_[d]; }
  /// Edge of a cell along axis d (at least min_cell; larger where a dilute grid was coarsened).
  double cell_size(int d) const { return 1.0 / inv_size_[d]; }
  int n_cells() const { return dims_[0] * dims_[1] * dims_[2]; }
  int cell_index(int cx, int cy, int cz) const { return (cz * dims_[1] + cy) * dims_[0] + cx; }
  /// The cell coordinates of position p (clamped into the grid).
  std::array<int, 3> coords(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      // Clamp in double before converting: a stray far outside a bounded box (or NaN) must
      // not overflow the int conversion.
      const double s = (p[d] - origin_[d]) * inv_size_[d];
      c[d] = s >= 0.0 ? (s < dims_[d] ? static_cast<int>(s) : dims_[d] - 1) : 0;
    }
    return c;
  }
  int cell_of(const Vec3& p) const {
    const auto c = coords(p);
    return cell_index(c[0], c[1], c[2]);
  }
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& order() const { return order_; }
  /// Cell of each binned particle.
  const std::vector<std::int32_t>& particle_cell() const { return particle_cell_; }
  /// Cell coordinates of the particle at position k of order().
  std::array<int, 3> coords_of_rank(std::uint32_t k) const {
    const int c = particle_cell_[order_[k]];
    return {c % dims_[0], (c / dims_[0]) % dims_[1], c / (dims_[0] * dims_[1])};
  }
  /// Position of each binned particle in order() (the inverse permutation).
  const std::vector<std::uint32_t>& rank() const { return rank_; }

 private:
  void layout(const Box& box, double min_cell, double margin, std::size_t n);
  void sort_into_cells(std::size_t n);

  std::array<int, 3> dims_{1, 1, 1};
  std::array<int, 3> inside_{1, 1, 1};  ///< cells across the box (periodic axes: per image)
  std::array<int, 3> margin_cells_{0, 0, 0};
  Vec3 origin_, inv_size_;
  std::vector<std::uint32_t> start_, order_, rank_;
  std::vector<std::int32_t> particle_cell_;
};

}  // namespace mesopart
