#include "mesopart/core/parallel.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {
// Fixed-size blocks of rows are built independently and concatenated in order, so the list is
// identical for any number of threads.
constexpr std::size_t kRowBlock = 512;

}  // namespace

double NeighborList::max_cutoff(const ParticleData& p) const {
  double rc = 0.0;
  const int ns = species_cutoff_.n_species();
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) rc = std::max(rc, species_cutoff_(a, b));
  if (radius_factor_ > 0.0) {
    double rmax = 0.0;
    for (std::size_t i = 0; i < p.n_local(); ++i) rmax = std::max(rmax, p.radius[i]);
    rc = std::max(rc, radius_factor_ * 2.0 * rmax);
  }
  return rc;
}

double NeighborList::pair_cutoff(const ParticleData& p, std::size_t i, std::size_t j) const {
  double rc = species_cutoff_.n_species() > 0 ? species_cutoff_(p.species[i], p.species[j]) : 0.0;
  if (radius_factor_ > 0.0) rc = std::max(rc, radius_factor_ * (p.radius[i] + p.radius[j]));
  return rc;
}

bool NeighborList::needs_rebuild(const ParticleData& p, const Box& box) const {
  if (builds_ == 0 || x_ref_.size() != p.n_local()) return true;
  double box_change = 0.0;
  const Vec3 l = box.lengths();
  for (int d = 0; d < 3; ++d) box_change = std::max(box_change, std::abs(l[d] - box_ref_[d]));
  const double allowed = 0.5 * skin_ - box_change;
  if (allowed <= 0.0) return true;
  const double allowed2 = allowed * allowed;
  double max2 = 0.0;
  const std::size_t n = p.n_local();
#pragma omp parallel for reduction(max : max2) schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) {
    const double d2 = norm2(p.x[i] - x_ref_[i]);
    // NaN must force a rebuild (where the caller's checks will catch it), not vanish in max.
    max2 = std::max(max2, d2 == d2 ? d2 : HUGE_VAL);
  }
  return max2 > allowed2;
}

void NeighborList::build(const ParticleData& p, const Box& box) {
  const std::size_t nl = p.n_local();
  const std::size_t nt = p.n_total();
  const double range = ghost_width(p);  // the largest list cut-off (interaction + skin)
  grid_.build_with_images(p, box, range / static_cast<double>(cell_subdivision_), range);

  // Squared list cut-offs per species pair; the per-particle radius rule is added per pair.
  const int ns = std::max(1, species_cutoff_.n_species());
  std::vector<double> list_cut2(static_cast<std::size_t>(ns * ns), 0.0);
  for (int a = 0; a < species_cutoff_.n_species(); ++a)
    for (int b = 0; b < species_cutoff_.n_species(); ++b) {
      const double r = species_cutoff_(a, b) + skin_;
      list_cut2[static_cast<std::size_t>(a * ns + b)] = species_cutoff_(a, b) > 0 ? r * r : 0.0;
    }
  const bool per_pair_radius = radius_factor_ > 0.0;
  const bool uniform_cut = ns == 1 && !per_pair_radius;
  const bool half = storage_ == NeighborStorage::half;

  // The stencil: how many cells a neighbour can be away along each axis, and for each (dy, dz)
  // the x reach left once the y and z gaps between the cells are taken off the range. Cells
  // whose nearest points are farther apart than the range are never scanned.
  std::array<int, 3> reach{};
  std::array<double, 3> size{};
  for (int d = 0; d < 3; ++d) {
    size[d] = grid_.cell_size(d);
    reach[d] = std::max(1, static_cast<int>(std::ceil(range / size[d] - 1e-9)));
  }
  const double range2 = range * range;
  auto gap2 = [&](int offset, int d) {
    const double g = std::max(0, std::abs(offset) - 1) * size[d];
    return g * g;
  };
  const int ny = 2 * reach[1] + 1;
  std::vector<int> x_reach(static_cast<std::size_t>(ny * (2 * reach[2] + 1)), -1);
  for (int dz = -reach[2]; dz <= reach[2]; ++dz)
    for (int dy = -reach[1]; dy <= reach[1]; ++dy) {
      const double e = gap2(dy, 1) + gap2(dz, 2);
      int rx = -1;
      for (int dx = 0; dx <= reach[0]; ++dx)
        if (gap2(dx, 0) + e < range2) rx = dx;
      x_reach[static_cast<std::size_t>((dz + reach[2]) * ny + dy + reach[1])] = rx;
    }

  // Particles copied in cell order, so a stencil row (a run of cells along x) is one
  // contiguous stretch of memory.
  const auto& start = grid_.start();
  const auto& order = grid_.order();
  const auto& rank = grid_.rank();
  std::vector<Vec3> xs(nt);
  std::vector<int> species_sorted(uniform_cut ? 0 : nt);
  std::vector<double> radius_sorted(per_pair_radius ? nt : 0);
  for (std::size_t k = 0; k < nt; ++k) {
    const std::uint32_t j = order[k];
    xs[k] = p.x[j];
    if (!uniform_cut) species_sorted[k] = p.species[j];
    if (per_pair_radius) radius_sorted[k] = p.radius[j];
  }
  const double uniform_cut2 = list_cut2[0];
  const bool any_body =
      std::any_of(p.body.begin(), p.body.end(), [](std::int32_t b) { return b >= 0; });
  const std::size_t n_blocks = (nl + kRowBlock - 1) / kRowBlock;
  std::vector<std::vector<std::uint32_t>> block_neighbors(n_blocks);
  std::vector<std::uint32_t> counts(nl, 0);

#pragma omp parallel for schedule(dynamic, 1) if (nl >= kParallelMinimum)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    auto& out = block_neighbors[b];
    out.clear();
    std::vector<std::uint32_t> row;  // candidates of one row (reused)
    const std::size_t i_end = std::min(nl, (b + 1) * kRowBlock);
    for (std::size_t i = b * kRowBlock; i < i_end; ++i) {
      const Vec3 xi = p.x[i];
      const int si = p.species[i];
      const double ri = per_pair_radius ? p.radius[i] : 0.0;
      const std::uint32_t own_rank = rank[i];
      const auto c = grid_.coords_of_rank(own_rank);
      std::size_t n = 0;
      // Half storage: each pair is listed by the particle whose cell comes first (the z-major
      // cell index; for an offset inside the stencil its sign is that of the first nonzero of
      // dz, dy, dx), and inside one cell by the one first in cell order. Only the forward half
      // of the stencil is scanned. A ghost sits exactly whole boxes of cells from its source
      // (CellGrid::build_with_images), so a local-ghost pair and its mirror image have opposite
      // offsets: exactly one of the two is listed. Full storage scans the whole stencil.
      for (int dz = half ? 0 : -reach[2]; dz <= reach[2]; ++dz) {
        const int cz = c[2] + dz;
        if (cz < 0 || cz >= grid_.cells(2)) continue;
        for (int dy = half && dz == 0 ? 0 : -reach[1]; dy <= reach[1]; ++dy) {
          const int cy = c[1] + dy;
          if (cy < 0 || cy >= grid_.cells(1)) continue;
          const int rx = x_reach[static_cast<std::size_t>((dz + reach[2]) * ny + dy + reach[1])];
          if (rx < 0) continue;
          const bool own_run = dz == 0 && dy == 0;
          const int x_lo = half && own_run ? c[0] : std::max(0, c[0] - rx);
          const int x_hi = std::min(grid_.cells(0) - 1, c[0] + rx);
          std::uint32_t k_begin = start[static_cast<std::size_t>(grid_.cell_index(x_lo, cy, cz))];
          const std::uint32_t k_end =
              start[static_cast<std::size_t>(grid_.cell_index(x_hi, cy, cz)) + 1];
          if (half && own_run) k_begin = own_rank + 1;
          if (k_end <= k_begin) continue;
          if (row.size() < n + (k_end - k_begin)) row.resize(2 * (n + (k_end - k_begin)));
          std::uint32_t* dst = row.data();
          // Branch-free filter: write every candidate, advance only over the accepted ones
          // (about one in four is: a branch here would often be mispredicted).
          const bool skip_self = !half && own_run;
          if (uniform_cut) {
            for (std::uint32_t k = k_begin; k < k_end; ++k) {
              const double r2 = norm2(xs[k] - xi);
              dst[n] = order[k];
              n += static_cast<std::size_t>((r2 < uniform_cut2) & !(skip_self & (k == own_rank)));
            }
          } else {
            for (std::uint32_t k = k_begin; k < k_end; ++k) {
              const double r2 = norm2(xs[k] - xi);
              double cut2 = list_cut2[static_cast<std::size_t>(si * ns + species_sorted[k])];
              if (per_pair_radius) {
                const double r = radius_factor_ * (ri + radius_sorted[k]) + skin_;
                cut2 = std::max(cut2, r * r);
              }
              dst[n] = order[k];
              n += static_cast<std::size_t>((r2 < cut2) & !(skip_self & (k == own_rank)));
            }
          }
        }
      }
      // Rows stay in scan order (cells, then index inside a cell): like the list itself a
      // function of positions and box only, so force sums are in the same order for any
      // thread count and after a resume. Sorting them by index cost as much as the scan and
      // did not speed up the force loops (bench_dpd BM_DpdAllTerms, bench_pair_kernels).
      const std::size_t before = out.size();
      if (any_body && p.body[i] >= 0) {
        const std::int32_t own_body = p.body[i];
        for (std::size_t m = 0; m < n; ++m)
          if (p.body[row[m]] != own_body) out.push_back(row[m]);
      } else {
        out.insert(out.end(), row.begin(), row.begin() + static_cast<std::ptrdiff_t>(n));
      }
      counts[i] = static_cast<std::uint32_t>(out.size() - before);
    }
  }

  offsets_.assign(nl + 1, 0);
  for (std::size_t i = 0; i < nl; ++i) offsets_[i + 1] = offsets_[i] + counts[i];
  neighbors_.resize(offsets_[nl]);
#pragma omp parallel for schedule(static) if (nl >= kParallelMinimum)
  for (std::size_t b = 0; b < n_blocks; ++b)
    std::copy(block_neighbors[b].begin(), block_neighbors[b].end(),
              neighbors_.begin() + offsets_[b * kRowBlock]);

  // Rows by z layer (counting sort keeps index order inside a layer). A layer is `reach`
  // cells thick, at least the list range, so a row touches only its own and the adjacent
  // layers; a thinner remainder at the top joins the last layer.
  const auto n_layers =
      static_cast<std::size_t>(std::max(1, grid_.cells(2) / reach[2]));
  layer_start_.assign(n_layers + 1, 0);
  std::vector<std::uint32_t> layer_of(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    const auto layer = static_cast<std::size_t>(grid_.coords_of_rank(rank[i])[2] / reach[2]);
    layer_of[i] = static_cast<std::uint32_t>(std::min(layer, n_layers - 1));
    ++layer_start_[layer_of[i] + 1];
  }
  for (std::size_t l = 0; l < n_layers; ++l) layer_start_[l + 1] += layer_start_[l];
  layer_rows_.resize(nl);
  {
    std::vector<std::uint32_t> fill(layer_start_.begin(), layer_start_.end() - 1);
    for (std::size_t i = 0; i < nl; ++i)
      layer_rows_[fill[layer_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  x_ref_.assign(p.x.begin(), p.x.begin() + static_cast<std::ptrdiff_t>(nl));
  box_ref_ = box.lengths();
  ++builds_;
}

void NeighborList::save_state(ByteWriter& w) const {
  w.put(builds_);
  w.put(box_ref_);
  w.put_vector(x_ref_);
}

void NeighborList::load_state(ByteReader& r) {
  builds_ = r.get<std::uint64_t>();
  box_ref_ = r.get<Vec3>();
  x_ref_ = r.get_vector<Vec3>();
  // A resumed set-up wraps these positions into the box: each must be finite and within a
  // few box lengths of it (they were inside at the build), or that wrap is undefined.
  const double reach = 1e6 * std::max({std::abs(box_ref_[0]), std::abs(box_ref_[1]),
                                       std::abs(box_ref_[2])});
  for (const Vec3& x : x_ref_)
    for (int d = 0; d < 3; ++d)
      if (!(std::abs(x[d]) <= reach))
        throw Error(fmt::format("checkpoint holds a neighbour-list reference position {} = {} "
                                "that no box wrapping can bring back",
                                "xyz"[d], x[d]),
                    "checkpoint", "the file is corrupt");
}

}  // namespace mesopart
