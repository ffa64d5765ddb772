// CellGrid: bins particles (locals and ghosts) into cubic-ish cells no smaller than the
// interaction range plus skin, so each particle's neighbours lie in its own and the 26
// adjacent cells. On periodic axes the grid covers the ghost layer too; on bounded axes it
// covers the box and clamps strays into the edge cells. CSR storage: cell c holds
// particles order[start[c] .. start[c+1]).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

class CellGrid {
 public:
  /// Lays out the grid for `box` with cells of at least `min_cell` and a ghost margin `margin`
  /// on periodic axes, then bins positions[0..n).
  void build(const std::vector<Vec3>& positions, std::size_t n, const Box& box, double min_cell,
             double margin);

  int cells(int d) const { return dims_[d]; }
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

 private:
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 origin_, inv_size_;
  std::vector<std::uint32_t> start_, order_;
  std::vector<std::int32_t> particle_cell_;
};

}  // namespace mesopart
