#include "mesopart/fibres/fibre_contacts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"
#include "mesopart/fibres/segment_distance.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart {

double spherocylinder_gap(const Vec3& c0, const Vec3& u0, double h0, double d0, const Vec3& c1,
                          const Vec3& u1, double h1, double d1) {
  return std::sqrt(closest_points(c0, u0, h0, c1, u1, h1).distance2) - 0.5 * (d0 + d1);
}

std::vector<Vec3> fold_fibre_centres(const FibreSet& fibres) {
  std::vector<Vec3> folded(fibres.centre);
  for (std::size_t i = 0; i < folded.size(); ++i) {
    // Checked before folding: Box::wrap would convert a NaN image count to an integer.
    if (!is_finite(folded[i]))
      throw Error(fmt::format("fibre {} has a centre that is not finite", i), "fibre centres");
    for (int k = 0; k < 3; ++k)
      if (fibres.box.periodic(k) &&
          std::abs(folded[i][k] - fibres.box.lo()[k]) > 1e9 * fibres.box.length(k))
        throw Error(fmt::format("fibre {} lies more than 10^9 box lengths away along {}", i,
                                "xyz"[k]),
                    "fibre centres", "fold the centres into the box first");
    Image ignored{0, 0, 0};
    fibres.box.wrap(folded[i], ignored);
  }
  return folded;
}

namespace {

constexpr const char* kWhere = "find_fibre_contacts";

// One axis of the cell grid. Periodic axes hold a whole number of cells across the box, so the
// cell one past the last is the first one of the next image: the virtual cell coordinate
// m = w + s * cells (w the cell, s the image) is what the +-1 stencil walks.
struct AxisGrid {
  double lo = 0.0;
  double inv_edge = 0.0;  // 0 when every fibre sits in one cell (zero extent)
  int cells = 1;
  bool periodic = false;
  double length = 0.0;  // box length (periodic axes), the displacement of one image

  int coordinate(double x) const {
    const double s = (x - lo) * inv_edge;
    // Clamped in double before the conversion; round-off can put a folded centre at s = cells.
    return s >= 0.0 ? (s < cells ? static_cast<int>(s) : cells - 1) : 0;
  }
};

// Cells of edge >= min_cell across an extent, at most 2^20 (the caller coarsens further).
int cells_across(double extent, double min_cell) {
  if (!(extent > 0.0)) return 1;
  const double c = std::floor(extent / min_cell);
  return c < 1.0 ? 1 : (c > 1048576.0 ? 1048576 : static_cast<int>(c));
}

// A neighbour cell along one axis: its coordinate and the image it lies in.
struct Step {
  int cell;
  int image;
};

int axis_steps(const AxisGrid& g, int c, std::array<Step, 3>& out) {
  int count = 0;
  for (int m = c - 1; m <= c + 1; ++m) {
    if (g.periodic) {
      // With 1 or 2 cells the three m are still distinct virtual cells, i.e. distinct
      // (cell, image) pairs: a pair within reach through two images is seen twice.
      const int image = m < 0 ? -1 : (m >= g.cells ? 1 : 0);
      out[static_cast<std::size_t>(count++)] = {m - image * g.cells, image};
    } else if (m >= 0 && m < g.cells) {
      out[static_cast<std::size_t>(count++)] = {m, 0};
    }
  }
  return count;
}

bool shift_less(const Image& a, const Image& b) {
  return a[0] != b[0] ? a[0] < b[0] : (a[1] != b[1] ? a[1] < b[1] : a[2] < b[2]);
}

// Sorts by (i, j, shift) in O(C + N): a counting sort on i, then each fibre's few contacts.
// The keys are unique, so the order does not depend on the input order (threads).
std::vector<FibreContact> sort_contacts(const std::vector<FibreContact>& in, std::size_t n) {
  std::vector<std::size_t> start(n + 1, 0);
  for (const FibreContact& c : in) ++start[c.i + 1];
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<FibreContact> out(in.size());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const FibreContact& c : in) out[fill[c.i]++] = c;
  for (std::size_t k = 0; k < n; ++k)
    if (start[k + 1] - start[k] > 1)
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(start[k]),
                out.begin() + static_cast<std::ptrdiff_t>(start[k + 1]),
                [](const FibreContact& a, const FibreContact& b) {
                  return a.j != b.j ? a.j < b.j : shift_less(a.shift, b.shift);
                });
  return out;
}

}  // namespace

std::vector<FibreContact> find_fibre_contacts(const FibreSet& fibres, double delta) {
  check_fibres(fibres, delta, kWhere);
  const std::size_t n = fibres.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(fmt::format("{} fibres: too many for 32-bit contact indices", n), kWhere);
  const Box& box = fibres.box;
  const std::vector<Vec3> folded = fold_fibre_centres(fibres);
  for (std::size_t i = 0; i < n; ++i)
    if (!is_finite(fibres.axis[i]))
      throw Error(fmt::format("fibre {} has an axis that is not finite", i), kWhere);
  if (n < 2) return {};

  // Grid: cells of edge >= L_max + delta, the farthest two centres can be and still connect
  // ((L_i + L_j) / 2 + delta). The margin keeps round-off in the cell coordinates harmless.
  const double reach = fibres.longest() + delta;
  std::array<AxisGrid, 3> grid;
  Vec3 extent;
  for (int k = 0; k < 3; ++k) {
    AxisGrid& g = grid[static_cast<std::size_t>(k)];
    g.periodic = box.periodic(k);
    if (g.periodic) {
      g.lo = box.lo()[k];
      g.length = box.length(k);
      extent[k] = g.length;
    } else {
      // Bounded: the grid covers the fibres wherever they are (no clamping of strays).
      double lo = folded[0][k], hi = folded[0][k];
      for (const Vec3& x : folded) {
        lo = std::min(lo, x[k]);
        hi = std::max(hi, x[k]);
      }
      g.lo = lo;
      extent[k] = hi - lo;
    }
  }
  // A dilute set (or tiny fibres in a large box) would get more cells than fibres: coarsen
  // until there are at most ~2 cells per fibre. Larger cells stay correct, only slower.
  double min_cell = reach * (1.0 + 1e-9);
  const double max_cells = std::max(64.0, 2.0 * static_cast<double>(n));
  for (;;) {
    double product = 1.0;
    for (int k = 0; k < 3; ++k) {
      grid[static_cast<std::size_t>(k)].cells = cells_across(extent[k], min_cell);
      product *= grid[static_cast<std::size_t>(k)].cells;
    }
    if (product <= max_cells) break;
    min_cell *= 1.25;
  }
  for (int k = 0; k < 3; ++k) {
    AxisGrid& g = grid[static_cast<std::size_t>(k)];
    g.inv_edge = extent[k] > 0.0 ? g.cells / extent[k] : 0.0;
  }
  const int nx = grid[0].cells, ny = grid[1].cells, nz = grid[2].cells;
  const std::size_t n_cells = static_cast<std::size_t>(nx) * ny * nz;

  // Counting sort into cells; the fibres' data copied in cell order, so a cell's fibres are
  // contiguous in memory (what the inner loop reads).
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> start(n_cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = folded[i];
    const std::size_t c =
        (static_cast<std::size_t>(grid[2].coordinate(x.z)) * ny + grid[1].coordinate(x.y)) * nx +
        grid[0].coordinate(x.x);
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  struct Packed {
    Vec3 centre, axis;
    double half_segment, diameter, half_length;  // (L - D)/2, D, L/2
    std::uint32_t index;
  };
  std::vector<Packed> packed(n);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 u = fibres.axis[i] / norm(fibres.axis[i]);
      packed[fill[cell_of[i]]++] = {folded[i],          u,
                                    fibres.half_segment(i), fibres.diameter[i],
                                    0.5 * fibres.length[i], static_cast<std::uint32_t>(i)};
    }
  }

  // Each pair is seen from both fibres' cells (as (a, b, s) and (b, a, -s)); it is kept from
  // the one earlier in cell order, so a neighbour cell before this one is skipped whole. The
  // gap is computed from the lower fibre index, exactly as the contact reports it.
  auto scan_cell = [&](std::size_t c, std::vector<FibreContact>& out) {
    const int cx = static_cast<int>(c % static_cast<std::size_t>(nx));
    const int cy = static_cast<int>((c / static_cast<std::size_t>(nx)) % static_cast<std::size_t>(ny));
    const int cz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
    std::array<Step, 3> sx{}, sy{}, sz{};
    const int kx = axis_steps(grid[0], cx, sx), ky = axis_steps(grid[1], cy, sy),
              kz = axis_steps(grid[2], cz, sz);
    for (int iz = 0; iz < kz; ++iz)
      for (int iy = 0; iy < ky; ++iy)
        for (int ix = 0; ix < kx; ++ix) {
          const Step& x = sx[static_cast<std::size_t>(ix)];
          const Step& y = sy[static_cast<std::size_t>(iy)];
          const Step& z = sz[static_cast<std::size_t>(iz)];
          const std::size_t w =
              (static_cast<std::size_t>(z.cell) * ny + static_cast<std::size_t>(y.cell)) * nx +
              static_cast<std::size_t>(x.cell);
          if (w < c) continue;
          const Image s{x.image, y.image, z.image};
          const Vec3 shift{s[0] * grid[0].length, s[1] * grid[1].length, s[2] * grid[2].length};
          for (std::uint32_t ra = start[c]; ra < start[c + 1]; ++ra) {
            const Packed& a = packed[ra];
            for (std::uint32_t rb = (w == c ? ra + 1 : start[w]); rb < start[w + 1]; ++rb) {
              const Packed& b = packed[rb];
              const Vec3 pb = b.centre + shift;
              const double limit = a.half_length + b.half_length + delta;
              // Bounding spheres: most candidates end here. The slack keeps a pair that
              // touches exactly from being lost to round-off.
              if (norm2(pb - a.centre) > limit * limit * (1.0 + 1e-9)) continue;
              FibreContact contact;
              if (a.index < b.index) {
                contact = {a.index, b.index, s,
                           spherocylinder_gap(a.centre, a.axis, a.half_segment, a.diameter, pb,
                                              b.axis, b.half_segment, b.diameter)};
              } else {
                contact = {b.index, a.index, Image{-s[0], -s[1], -s[2]},
                           spherocylinder_gap(b.centre, b.axis, b.half_segment, b.diameter,
                                              a.centre - shift, a.axis, a.half_segment,
                                              a.diameter)};
              }
              if (contact.gap <= delta) out.push_back(contact);
            }
          }
        }
  };

  std::vector<std::vector<FibreContact>> found(1);
#ifdef MESOPART_HAVE_OPENMP
  if (n >= kParallelMinimum && omp_get_max_threads() > 1) {
#pragma omp parallel
    {
#pragma omp single
      found.resize(static_cast<std::size_t>(omp_get_num_threads()));
      std::vector<FibreContact>& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 16)
      for (std::size_t c = 0; c < n_cells; ++c) scan_cell(c, mine);
    }
  } else {
    for (std::size_t c = 0; c < n_cells; ++c) scan_cell(c, found[0]);
  }
#else
  for (std::size_t c = 0; c < n_cells; ++c) scan_cell(c, found[0]);
#endif
  if (found.size() == 1) return sort_contacts(found[0], n);
  std::vector<FibreContact> all;
  std::size_t total = 0;
  for (const auto& f : found) total += f.size();
  all.reserve(total);
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return sort_contacts(all, n);
}

}  // namespace mesopart
