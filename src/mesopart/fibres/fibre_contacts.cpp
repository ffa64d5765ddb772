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

// Cells are at least half the reach (L_max + delta) wide, and a fibre meets the cells within
// kStencil = 2 of its own along each axis: a finer grid than cells of the full reach and a
// 3 x 3 x 3 stencil, so that culling whole cells by their distance to the fibre leaves about a
// third of the candidates.
constexpr int kStencil = 2;
constexpr int kSpan = 2 * kStencil + 1;

// One axis of the cell grid. Periodic axes hold a whole number of cells across the box, so the
// cell one past the last is the first one of the next image: the stencil walks virtual cell
// coordinates m = w + s * cells (w the cell, s the image).
struct AxisGrid {
  double lo = 0.0;
  double edge = 0.0;      // 0 when every fibre sits in one cell (zero extent)
  double inv_edge = 0.0;  // 1 / edge, or 0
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

// The stencil along one axis around cell coordinate c: for each offset o = m - c + kStencil,
// the cell and image of virtual cell m, its extent [from, to) in the unwrapped frame, and
// whether it exists (bounded axes stop at the edges). With fewer cells than the stencil on a
// periodic axis the virtual cells are still distinct (cell, image) pairs: a pair within reach
// through several images is met once per image.
struct AxisStencil {
  std::array<int, kSpan> cell{}, image{};
  std::array<double, kSpan> from{}, to{};
  std::array<bool, kSpan> exists{};
};

AxisStencil axis_stencil(const AxisGrid& g, int c) {
  AxisStencil st;
  for (int o = 0; o < kSpan; ++o) {
    const auto q = static_cast<std::size_t>(o);
    const int m = c + o - kStencil;
    int image = 0;
    if (g.periodic) {
      image = m >= 0 ? m / g.cells : -((-m + g.cells - 1) / g.cells);  // floor(m / cells)
    } else if (m < 0 || m >= g.cells) {
      continue;
    }
    st.exists[q] = true;
    st.image[q] = image;
    st.cell[q] = m - image * g.cells;
    st.from[q] = g.lo + m * g.edge;
    st.to[q] = g.lo + (m + 1) * g.edge;
  }
  return st;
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

  // Grid: cells of edge >= (L_max + delta) / kStencil; L_max + delta is the farthest two
  // centres can be and still connect ((L_i + L_j) / 2 + delta), so every partner lies within
  // kStencil cells. The margin keeps round-off in the cell coordinates harmless.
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
  double min_cell = reach / kStencil * (1.0 + 1e-9);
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
    g.edge = extent[k] > 0.0 ? extent[k] / g.cells : 0.0;
    g.inv_edge = extent[k] > 0.0 ? g.cells / extent[k] : 0.0;
  }
  // How far a centre may stray from its cell's extent by round-off in the binning.
  double tolerance = 0.0;
  for (int k = 0; k < 3; ++k) {
    const AxisGrid& g = grid[static_cast<std::size_t>(k)];
    tolerance = std::max(tolerance, 1e-9 * (std::abs(g.lo) + (g.cells + kSpan) * g.edge));
  }
  const double half_longest = 0.5 * fibres.longest();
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
  // What every candidate reads (centre, L/2) apart from what only the survivors of the
  // bounding-sphere test read, so the hot loop streams 32 bytes per fibre.
  struct Hot {
    Vec3 centre;
    double half_length;  // L / 2
  };
  struct Cold {
    Vec3 axis;
    double half_segment, diameter;  // (L - D) / 2, D
    std::uint32_t index;
  };
  std::vector<Hot> hot(n);
  std::vector<Cold> cold(n);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t r = fill[cell_of[i]]++;
      hot[r] = {folded[i], 0.5 * fibres.length[i]};
      cold[r] = {fibres.axis[i] / norm(fibres.axis[i]), fibres.half_segment(i),
                 fibres.diameter[i], static_cast<std::uint32_t>(i)};
    }
  }
  // The slack on the two necessary conditions below keeps a pair that touches exactly from
  // being lost to their round-off; the exact test decides.
  constexpr double slack = 1.0 + 1e-9;

  // Each pair is seen from both fibres (as (a, b, s) and (b, a, -s)) and kept from the one
  // earlier in cell order, rank a < rank b. Along x the stencil's cells of one image are
  // consecutive in memory, so each row of the stencil is one or two contiguous rank ranges.
  // The gap is computed from the lower fibre index, exactly as the contact reports it.
  auto scan_cell = [&](std::size_t c, std::vector<FibreContact>& out) {
    if (start[c] == start[c + 1]) return;
    const int cx = static_cast<int>(c % static_cast<std::size_t>(nx));
    const int cy = static_cast<int>((c / static_cast<std::size_t>(nx)) % static_cast<std::size_t>(ny));
    const int cz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
    const std::array<AxisStencil, 3> st{axis_stencil(grid[0], cx), axis_stencil(grid[1], cy),
                                        axis_stencil(grid[2], cz)};
    constexpr std::size_t mid = kStencil;
    for (std::uint32_t ra = start[c]; ra < start[c + 1]; ++ra) {
      const Hot& a = hot[ra];
      const Cold& ca = cold[ra];
      // Squared distance from a's centre to each stencil slab, per axis: a cell farther than
      // L_a/2 + L_max/2 + delta holds no partner of a (a's own slab: 0).
      std::array<std::array<double, kSpan>, 3> d2{};
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t o = 0; o < kSpan; ++o) {
          const double x = a.centre[static_cast<int>(k)];
          const double d = std::max({0.0, st[k].from[o] - x, x - st[k].to[o]}) - tolerance;
          d2[k][o] = d > 0.0 ? d * d : 0.0;
        }
      const double cull = a.half_length + half_longest + delta;
      const double cull2 = cull * cull * slack;
      for (std::size_t oz = 0; oz < kSpan; ++oz) {
        if (!st[2].exists[oz] || d2[2][oz] > cull2) continue;
        for (std::size_t oy = 0; oy < kSpan; ++oy) {
          const double dyz = d2[2][oz] + d2[1][oy];
          if (!st[1].exists[oy] || dyz > cull2) continue;
          // The slabs along x within reach: an interval around a's own.
          std::size_t lo = mid, hi = mid;
          while (lo > 0 && st[0].exists[lo - 1] && d2[0][lo - 1] + dyz <= cull2) --lo;
          while (hi + 1 < kSpan && st[0].exists[hi + 1] && d2[0][hi + 1] + dyz <= cull2) ++hi;
          const std::size_t row = (static_cast<std::size_t>(st[2].cell[oz]) * ny +
                                   static_cast<std::size_t>(st[1].cell[oy])) * nx;
          for (std::size_t first = lo; first <= hi;) {
            // Consecutive virtual cells of one image are consecutive cells.
            std::size_t last = first;
            while (last < hi && st[0].image[last + 1] == st[0].image[first]) ++last;
            const Image s{st[0].image[first], st[1].image[oy], st[2].image[oz]};
            const Vec3 shift{s[0] * grid[0].length, s[1] * grid[1].length,
                             s[2] * grid[2].length};
            const std::uint32_t begin = std::max(
                ra + 1, start[row + static_cast<std::size_t>(st[0].cell[first])]);
            const std::uint32_t end = start[row + static_cast<std::size_t>(st[0].cell[last]) + 1];
            first = last + 1;
            for (std::uint32_t rb = begin; rb < end; ++rb) {
              const Hot& b = hot[rb];
              const Vec3 pb = b.centre + shift;
              const Vec3 r = pb - a.centre;
              // Bounding spheres: most candidates end here.
              const double limit = a.half_length + b.half_length + delta;
              if (norm2(r) > limit * limit * slack) continue;
              // b's centre must lie within h_b + (D_a + D_b)/2 + delta of a's segment (some
              // point of b's segment is within (D_a + D_b)/2 + delta of it): a capsule around
              // a, a third of the sphere's volume for L/D = 10, for a few flops.
              const Cold& cb = cold[rb];
              const double along = std::clamp(dot(r, ca.axis), -ca.half_segment, ca.half_segment);
              const double capsule = cb.half_segment + 0.5 * (ca.diameter + cb.diameter) + delta;
              if (norm2(r - along * ca.axis) > capsule * capsule * slack) continue;
              FibreContact contact;
              if (ca.index < cb.index) {
                contact = {ca.index, cb.index, s,
                           spherocylinder_gap(a.centre, ca.axis, ca.half_segment, ca.diameter, pb,
                                              cb.axis, cb.half_segment, cb.diameter)};
              } else {
                contact = {cb.index, ca.index, Image{-s[0], -s[1], -s[2]},
                           spherocylinder_gap(b.centre, cb.axis, cb.half_segment, cb.diameter,
                                              a.centre - shift, ca.axis, ca.half_segment,
                                              ca.diameter)};
              }
              if (contact.gap <= delta) out.push_back(contact);
            }
          }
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
#pragma omp for schedule(dynamic, 64)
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
