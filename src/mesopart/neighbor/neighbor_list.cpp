#include "mesopart/core/parallel.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace mesopart {

namespace {
// Fixed-size blocks of rows are built independently and concatenated in order, so the list is
// identical for any number of threads.
constexpr std::size_t kRowBlock = 512;

bool lexicographically_positive(const GhostShift& s) {
  if (s[2] != 0) return s[2] > 0;
  if (s[1] != 0) return s[1] > 0;
  return s[0] > 0;
}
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
  const double width = ghost_width(p);
  grid_.build(p.x, nt, box, width, width);

  // Squared list cut-offs per species pair; the per-particle radius rule is added per pair.
  const int ns = std::max(1, species_cutoff_.n_species());
  std::vector<double> list_cut2(static_cast<std::size_t>(ns * ns), 0.0);
  for (int a = 0; a < species_cutoff_.n_species(); ++a)
    for (int b = 0; b < species_cutoff_.n_species(); ++b) {
      const double r = species_cutoff_(a, b) + skin_;
      list_cut2[static_cast<std::size_t>(a * ns + b)] = species_cutoff_(a, b) > 0 ? r * r : 0.0;
    }
  const bool per_pair_radius = radius_factor_ > 0.0;
  const bool half = storage_ == NeighborStorage::half;

  const std::size_t n_blocks = (nl + kRowBlock - 1) / kRowBlock;
  std::vector<std::vector<std::uint32_t>> block_neighbors(n_blocks);
  std::vector<std::uint32_t> counts(nl, 0);
  const auto& start = grid_.start();
  const auto& order = grid_.order();

#pragma omp parallel for schedule(dynamic, 1) if (nl >= kParallelMinimum)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    auto& out = block_neighbors[b];
    out.clear();
    const std::size_t i_end = std::min(nl, (b + 1) * kRowBlock);
    for (std::size_t i = b * kRowBlock; i < i_end; ++i) {
      const Vec3 xi = p.x[i];
      const int si = p.species[i];
      const auto c = grid_.coords(xi);
      const std::size_t before = out.size();
      for (int cz = std::max(0, c[2] - 1); cz <= std::min(grid_.cells(2) - 1, c[2] + 1); ++cz)
        for (int cy = std::max(0, c[1] - 1); cy <= std::min(grid_.cells(1) - 1, c[1] + 1); ++cy)
          for (int cx = std::max(0, c[0] - 1); cx <= std::min(grid_.cells(0) - 1, c[0] + 1);
               ++cx) {
            const auto cell = static_cast<std::size_t>(grid_.cell_index(cx, cy, cz));
            for (std::uint32_t k = start[cell]; k < start[cell + 1]; ++k) {
              const std::uint32_t j = order[k];
              if (j == i) continue;
              if (half) {
                if (j < nl) {
                  if (j < i) continue;
                } else if (!lexicographically_positive(p.ghost_shift[j - nl])) {
                  continue;
                }
              }
              const double r2 = norm2(p.x[j] - xi);
              double cut2 = list_cut2[static_cast<std::size_t>(si * ns + p.species[j])];
              if (per_pair_radius) {
                const double r = radius_factor_ * (p.radius[i] + p.radius[j]) + skin_;
                cut2 = std::max(cut2, r * r);
              }
              if (r2 >= cut2) continue;
              if (exclude_ && exclude_(i, j)) continue;
              out.push_back(j);
            }
          }
      // Rows sorted by index: the order of force sums then depends only on which pairs are
      // listed, not on the cell layout.
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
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

  // Rows by z layer of cells (counting sort keeps index order inside a layer).
  const auto n_layers = static_cast<std::size_t>(grid_.cells(2));
  layer_start_.assign(n_layers + 1, 0);
  std::vector<std::uint32_t> layer_of(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    layer_of[i] = static_cast<std::uint32_t>(grid_.coords(p.x[i])[2]);
    ++layer_start_[layer_of[i] + 1];
  }
  for (std::size_t l = 0; l < n_layers; ++l) layer_start_[l + 1] += layer_start_[l];
  layer_rows_.resize(nl);
  {
    std::vector<std::uint32_t> fill(layer_start_.begin(), layer_start_.end() - 1);
    for (std::size_t i = 0; i < nl; ++i) layer_rows_[fill[layer_of[i]]++] = static_cast<std::uint32_t>(i);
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
}

}  // namespace mesopart
