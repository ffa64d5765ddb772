// EventCellGrid: the periodic cell grid of an event-driven engine. Each particle sits in the
// cell it was in at its last cell-crossing event (not the one its position would give now),
// so the grid changes only at events. A neighbour is a (cell, periodic shift) pair, which stays
// right when an axis has only 1 or 2 cells: every image within one cell width is visited once.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

using CellCoord = std::array<int, 3>;

class EventCellGrid {
 public:
  /// Cells at least `min_width` wide on every axis of `box`: floor(L / min_width) per axis, at
  /// least 1, and at most `max_cells_per_axis` when that is > 0. Empties the grid.
  void reset(const Box& box, double min_width, int max_cells_per_axis, std::size_t n_particles) {
    lo_ = box.lo();
    for (int d = 0; d < 3; ++d) {
      int n = std::max(1, static_cast<int>(std::floor(box.length(d) / min_width)));
      if (max_cells_per_axis > 0) n = std::min(n, max_cells_per_axis);
      cells_[d] = n;
      width_[d] = box.length(d) / n;
    }
    members_.assign(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2], {});
    coord_.assign(n_particles, CellCoord{0, 0, 0});
    slot_.assign(n_particles, 0);
  }

  const CellCoord& cells_per_axis() const { return cells_; }
  const Vec3& width() const { return width_; }
  std::size_t n_cells() const { return members_.size(); }

  /// The cell holding position x (x inside the box, up to round-off: clamped onto the grid).
  CellCoord coordinate_of(const Vec3& x) const {
    CellCoord c;
    for (int d = 0; d < 3; ++d)
      c[d] =
          std::clamp(static_cast<int>(std::floor((x[d] - lo_[d]) / width_[d])), 0, cells_[d] - 1);
    return c;
  }
  int flat(const CellCoord& c) const { return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0]; }

  /// Puts particle i into cell c (it must not be in one).
  void insert(std::uint32_t i, const CellCoord& c) {
    auto& list = members_[static_cast<std::size_t>(flat(c))];
    coord_[i] = c;
    slot_[i] = static_cast<std::uint32_t>(list.size());
    list.push_back(i);
  }
  /// Moves particle i into cell c.
  void move(std::uint32_t i, const CellCoord& c) {
    auto& list = members_[static_cast<std::size_t>(flat(coord_[i]))];
    const std::uint32_t last = list.back();
    list[slot_[i]] = last;
    slot_[last] = slot_[i];
    list.pop_back();
    insert(i, c);
  }
  const CellCoord& cell_of(std::uint32_t i) const { return coord_[i]; }
  std::span<const std::uint32_t> members(int flat_cell) const {
    return members_[static_cast<std::size_t>(flat_cell)];
  }

  /// The cell at `offset` (each component -1, 0 or 1) from c, and how many box lengths the
  /// periodic wrap moved it by: a particle listed there is seen from c at x + shift * L.
  struct Neighbor {
    int cell;
    CellCoord shift;
  };
  Neighbor neighbor(const CellCoord& c, const CellCoord& offset) const {
    CellCoord n, shift;
    for (int d = 0; d < 3; ++d) {
      const int raw = c[d] + offset[d];
      shift[d] = raw < 0 ? -1 : (raw >= cells_[d] ? 1 : 0);
      n[d] = raw - shift[d] * cells_[d];
    }
    return {flat(n), shift};
  }

  /// Writes the grid verbatim: the cells, and each cell's member list in its order (which sets
  /// the order predictions visit neighbours in, and so the order of pushes and of ties).
  void save_state(ByteWriter& out) const {
    out.put(lo_);
    out.put(cells_);
    out.put(width_);
    out.put<std::uint64_t>(members_.size());
    for (const auto& list : members_) out.put_vector(list);
    out.put_vector(coord_);
    out.put_vector(slot_);
  }
  /// Restores what save_state wrote; throws Error when it does not describe n_particles
  /// particles in a consistent grid.
  void load_state(ByteReader& in, std::size_t n_particles) {
    auto fail = [] {
      throw Error("the saved cell grid is inconsistent", "checkpoint",
                  "the checkpoint is corrupt or from another input");
    };
    const auto lo = in.get<Vec3>();
    const auto cells = in.get<CellCoord>();
    const auto width = in.get<Vec3>();
    const auto n_cells = in.get<std::uint64_t>();
    for (const int c : cells)
      if (c < 1) fail();
    if (n_cells != static_cast<std::uint64_t>(cells[0]) * static_cast<std::uint64_t>(cells[1]) *
                       static_cast<std::uint64_t>(cells[2]))
      fail();
    std::vector<std::vector<std::uint32_t>> members;
    members.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(n_cells, 1u << 20)));
    std::size_t listed = 0;
    for (std::uint64_t c = 0; c < n_cells; ++c) {
      members.push_back(in.get_vector<std::uint32_t>());
      for (const std::uint32_t i : members.back())
        if (i >= n_particles) fail();
      listed += members.back().size();
    }
    auto coord = in.get_vector<CellCoord>();
    auto slot = in.get_vector<std::uint32_t>();
    if (listed != n_particles || coord.size() != n_particles || slot.size() != n_particles) fail();
    lo_ = lo;
    cells_ = cells;
    width_ = width;
    members_ = std::move(members);
    coord_ = std::move(coord);
    slot_ = std::move(slot);
    for (std::uint32_t i = 0; i < n_particles; ++i) {
      for (int d = 0; d < 3; ++d)
        if (coord_[i][d] < 0 || coord_[i][d] >= cells_[d]) fail();
      const auto& list = members_[static_cast<std::size_t>(flat(coord_[i]))];
      if (slot_[i] >= list.size() || list[slot_[i]] != i) fail();
    }
  }

  /// The face of cell coordinate `coord` on `axis` in direction dir (+1 upper, -1 lower).
  double face(int axis, int coord, int dir) const {
    return lo_[axis] + (coord + (dir > 0 ? 1 : 0)) * width_[axis];
  }

 private:
  Vec3 lo_{};
  CellCoord cells_{1, 1, 1};
  Vec3 width_{1, 1, 1};
  std::vector<std::vector<std::uint32_t>> members_;
  std::vector<CellCoord> coord_;
  std::vector<std::uint32_t> slot_;
};

/// A Neighbor's shift in lengths: shift * L per axis, for the box lengths L.
inline Vec3 scaled_shift(const CellCoord& shift, const Vec3& lengths) {
  return {shift[0] * lengths.x, shift[1] * lengths.y, shift[2] * lengths.z};
}

}  // namespace mesopart
