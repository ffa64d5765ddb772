#include "mesopart/particles/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>
#include <vector>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr double kSphereVolumeFactor = 4.0 / 3.0 * std::numbers::pi;
const char* const kWhere = "random insertion";

// One level of the overlap search: a uniform grid over the whole box holding spheres of
// radius <= grid_radius, with cells of at least 2 grid_radius. Each cell keeps its first
// kSlots spheres inline in one 64-byte line, so a lookup reads the cells around the candidate
// nearly contiguously (random sphere indices would cost a cache miss per sphere); further
// spheres of a full cell go to a per-cell linked list.
class OverlapGrid {
 public:
  OverlapGrid(const Box& box, double grid_radius, std::size_t capacity)
      : box_(box), grid_radius_(grid_radius) {
    const double min_cell = 2.0 * grid_radius;
    for (int d = 0; d < 3; ++d)
      dims_[d] = static_cast<int>(std::clamp(std::floor(box.length(d) / min_cell), 1.0, 1.0e6));
    // Keep the cell count O(capacity): tiny spheres in a huge box would otherwise make far
    // more cells than spheres. Coarser cells stay correct (they only hold more spheres).
    const double budget = static_cast<double>(capacity) + 1000.0;
    const double total = static_cast<double>(dims_[0]) * dims_[1] * dims_[2];
    if (total > budget) {
      const double shrink = std::cbrt(total / budget);
      for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, static_cast<int>(dims_[d] / shrink));
    }
    for (int d = 0; d < 3; ++d) {
      cell_length_[d] = box.length(d) / dims_[d];
      inv_cell_length_[d] = dims_[d] / box.length(d);
    }
    const std::size_t n_cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    cells_.resize(n_cells);
    fill_.assign(n_cells, 0);
    overflow_head_.assign(n_cells, -1);
  }

  void add(Vec3 x, double r) {
    // Stored positions lie in the box on periodic axes, so a cell's shift is that of its image.
    for (int d = 0; d < 3; ++d)
      if (box_.periodic(d))
        x[d] -= box_.length(d) * std::floor((x[d] - box_.lo()[d]) / box_.length(d));
    ++size_;
    const auto c = coords(x);
    const std::size_t cell = cell_index(c[0], c[1], c[2]);
    if (fill_[cell] < kSlots) {
      cells_[cell].slot[fill_[cell]++] = {x, r};
      return;
    }
    overflow_.push_back({x, r});
    overflow_next_.push_back(overflow_head_[cell]);
    overflow_head_[cell] = static_cast<std::int32_t>(overflow_.size() - 1);
  }

  std::size_t size() const { return size_; }

  /// True when a sphere (x, r) would overlap a stored one.
  bool overlaps(const Vec3& x, double r) {
    // Per axis, the cells within reach with the periodic shift that brings their spheres next
    // to x (so the hot loop needs no minimum image) and the gap from x to the cell's slab.
    const double reach_length = r + grid_radius_;
    const auto c = coords(x);
    bool need_min_image = false;
    for (int d = 0; d < 3; ++d) {
      const double l = box_.length(d);
      const double h = cell_length_[d];
      const double offset = x[d] - box_.lo()[d] - c[d] * h;  // position inside its cell
      const int reach = static_cast<int>(std::ceil(reach_length * inv_cell_length_[d]));
      auto& cells = axis_cells_[d];
      cells.clear();
      auto gap = [&](int k) {
        return k < c[d] ? offset - (k + 1 - c[d]) * h : (k > c[d] ? (k - c[d]) * h - offset : 0.0);
      };
      if (box_.periodic(d) && 2 * reach + 1 > dims_[d]) {
        // The reach wraps onto itself: visit each cell once and take minimum images.
        need_min_image = true;
        for (int k = 0; k < dims_[d]; ++k) cells.push_back({k, 0.0, 0.0});
      } else if (box_.periodic(d)) {
        for (int k = c[d] - reach; k <= c[d] + reach; ++k) {
          const int wrapped = k < 0 ? k + dims_[d] : (k >= dims_[d] ? k - dims_[d] : k);
          const double shift = k < 0 ? -l : (k >= dims_[d] ? l : 0.0);
          cells.push_back({wrapped, shift, gap(k)});
        }
      } else {
        for (int k = std::max(0, c[d] - reach); k <= std::min(dims_[d] - 1, c[d] + reach); ++k)
          cells.push_back({k, 0.0, gap(k)});
      }
    }
    auto hits = [&](const Sphere& s, const Vec3& shift) {
      Vec3 dx = x - (s.x + shift);
      if (need_min_image) dx = box_.min_image(dx);
      return norm2(dx) < (r + s.r) * (r + s.r);
    };
    const double reach2 = reach_length * reach_length;
    // Ask for every cell line up front: the loads then overlap instead of queueing behind
    // each other (the lookup is bound by memory latency, not arithmetic).
    for (const AxisCell& cz : axis_cells_[2])
      for (const AxisCell& cy : axis_cells_[1])
        for (const AxisCell& cx : axis_cells_[0])
          __builtin_prefetch(&cells_[cell_index(cx.index, cy.index, cz.index)]);
    // The candidate's own cell first: it holds the likeliest overlap, and most candidates
    // are rejected, so an early hit saves visiting the rest.
    const std::size_t own = cell_index(c[0], c[1], c[2]);
    if (cell_hits(own, {}, need_min_image, hits)) return true;
    for (const AxisCell& cz : axis_cells_[2])
      for (const AxisCell& cy : axis_cells_[1]) {
        const double gap_yz = cz.gap * cz.gap + cy.gap * cy.gap;
        if (gap_yz >= reach2) continue;
        for (const AxisCell& cx : axis_cells_[0]) {
          if (gap_yz + cx.gap * cx.gap >= reach2) continue;
          const std::size_t cell = cell_index(cx.index, cy.index, cz.index);
          if (cell == own && !need_min_image) continue;  // done above (with zero shift)
          if (cell_hits(cell, {cx.shift, cy.shift, cz.shift}, need_min_image, hits)) return true;
        }
      }
    return false;
  }

 private:
  template <class Hits>
  bool cell_hits(std::size_t cell, const Vec3& shift, bool min_image, const Hits& hits) const {
    const int filled = fill_[cell];
    if (min_image) {
      // The minimum image would fold the far-away sentinel of an empty slot back into the
      // box, so only filled slots are tested here.
      for (int k = 0; k < filled; ++k)
        if (hits(cells_[cell].slot[static_cast<std::size_t>(k)], shift)) return true;
    } else {
      // Empty slots hold a far-away sentinel: testing both slots of every cell avoids a
      // data-dependent (mispredicted) branch on the fill count.
      bool hit = false;
      for (const Sphere& sphere : cells_[cell].slot) hit |= hits(sphere, shift);
      if (hit) return true;
    }
    if (filled < kSlots) return false;
    for (std::int32_t j = overflow_head_[cell]; j >= 0;
         j = overflow_next_[static_cast<std::size_t>(j)])
      if (hits(overflow_[static_cast<std::size_t>(j)], shift)) return true;
    return false;
  }

  struct Sphere {
    Vec3 x;  ///< centre, in the box on periodic axes
    double r;
  };
  static constexpr std::uint8_t kSlots = 2;
  // Far enough that no contact can reach it, small enough that its square stays finite.
  static constexpr double kNowhere = 1e100;
  struct alignas(64) CellSlots {
    std::array<Sphere, kSlots> slot{
        {{{kNowhere, kNowhere, kNowhere}, 0.0}, {{kNowhere, kNowhere, kNowhere}, 0.0}}};
  };
  struct AxisCell {
    int index;     ///< cell coordinate inside the grid
    double shift;  ///< periodic shift added to the positions stored in that cell
    double gap;    ///< distance from the candidate to the cell's slab along this axis
  };

  std::array<int, 3> coords(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      double u = x[d] - box_.lo()[d];
      if (box_.periodic(d)) u -= box_.length(d) * std::floor(u / box_.length(d));
      const double k = std::floor(u * inv_cell_length_[d]);
      c[d] = static_cast<int>(std::clamp(k, 0.0, static_cast<double>(dims_[d] - 1)));
    }
    return c;
  }
  std::size_t cell_index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(cy)) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>(cx);
  }

  const Box& box_;
  double grid_radius_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 cell_length_, inv_cell_length_;
  std::vector<CellSlots> cells_;
  std::vector<std::uint8_t> fill_;  ///< spheres in each cell's slots
  std::vector<std::int32_t> overflow_head_, overflow_next_;
  std::vector<Sphere> overflow_;
  std::size_t size_ = 0;
  std::array<std::vector<AxisCell>, 3> axis_cells_;
};

// Levels of OverlapGrid for polydisperse spheres (a hierarchical grid, as in Ogarko & Luding,
// Comput. Phys. Commun. 183, 931, 2012): level k holds radii in (r_top / 2^(k+1), r_top / 2^k],
// so every level's cells fit its own spheres, and a few large spheres neither force huge
// cells on the small ones nor get checked one by one. Monodisperse needs one level.
class MultiLevelGrid {
 public:
  static constexpr int kMaxLevels = 12;

  /// `radii`: every radius that will be added (sizes the levels).
  MultiLevelGrid(const Box& box, const std::vector<double>& radii) {
    r_top_ = *std::max_element(radii.begin(), radii.end());
    double r_bottom = r_top_;
    for (const double r : radii)
      if (r > 0.0) r_bottom = std::min(r_bottom, r);
    const int n_levels =
        std::min(kMaxLevels, 1 + static_cast<int>(std::floor(std::log2(r_top_ / r_bottom))));
    levels_.reserve(static_cast<std::size_t>(n_levels));
    std::vector<std::size_t> capacity(static_cast<std::size_t>(n_levels), 0);
    for (const double r : radii) ++capacity[static_cast<std::size_t>(level_of(r, n_levels))];
    for (int k = 0; k < n_levels; ++k)
      levels_.emplace_back(box, std::ldexp(r_top_, -k), capacity[static_cast<std::size_t>(k)]);
  }

  void add(const Vec3& x, double r) {
    levels_[static_cast<std::size_t>(level_of(r, static_cast<int>(levels_.size())))].add(x, r);
  }

  bool overlaps(const Vec3& x, double r) {
    // The candidate's own level first: with the largest spheres inserted first, it is the
    // densest one around the candidate.
    const auto own = static_cast<std::size_t>(level_of(r, static_cast<int>(levels_.size())));
    if (levels_[own].size() > 0 && levels_[own].overlaps(x, r)) return true;
    for (std::size_t k = 0; k < levels_.size(); ++k)
      if (k != own && levels_[k].size() > 0 && levels_[k].overlaps(x, r)) return true;
    return false;
  }

 private:
  int level_of(double r, int n_levels) const {
    if (!(r > 0.0)) return n_levels - 1;
    int k = std::clamp(static_cast<int>(std::floor(std::log2(r_top_ / r))), 0, n_levels - 1);
    while (k > 0 && r > std::ldexp(r_top_, -k)) --k;  // round-off in log2 must not misfile r
    return k;
  }

  double r_top_ = 0.0;
  std::vector<OverlapGrid> levels_;
};

bool finite_positive(double v) {
  return v > 0.0 && std::isfinite(v);
}

}  // namespace

RadiusDistribution RadiusDistribution::mono(double radius) {
  RadiusDistribution d;
  d.kind = Kind::mono;
  d.radius = radius;
  return d;
}

RadiusDistribution RadiusDistribution::bidisperse(double small_radius, double large_radius,
                                                  double large_fraction) {
  RadiusDistribution d;
  d.kind = Kind::bidisperse;
  d.radius = small_radius;
  d.large_radius = large_radius;
  d.large_fraction = large_fraction;
  return d;
}

RadiusDistribution RadiusDistribution::lognormal(double median, double sigma) {
  RadiusDistribution d;
  d.kind = Kind::lognormal;
  d.radius = median;
  d.sigma = sigma;
  return d;
}

void RadiusDistribution::validate() const {
  if (!finite_positive(radius))
    throw Error(fmt::format("sphere radius {} must be positive", radius), kWhere);
  if (kind == Kind::bidisperse) {
    if (!finite_positive(large_radius))
      throw Error(
          fmt::format("second radius {} of the bidisperse mixture must be positive", large_radius),
          kWhere);
    if (!(large_fraction >= 0.0 && large_fraction <= 1.0))
      throw Error(
          fmt::format("number fraction {} of the second radius must lie in [0, 1]", large_fraction),
          kWhere);
  }
  if (kind == Kind::lognormal && !(sigma >= 0.0 && std::isfinite(sigma)))
    throw Error(fmt::format("lognormal sigma {} must be zero or positive", sigma), kWhere);
}

double RadiusDistribution::mean_radius_cubed() const {
  switch (kind) {
    case Kind::mono:
      return radius * radius * radius;
    case Kind::bidisperse:
      return (1.0 - large_fraction) * radius * radius * radius +
             large_fraction * large_radius * large_radius * large_radius;
    case Kind::lognormal:
      return radius * radius * radius * std::exp(4.5 * sigma * sigma);
  }
  return 0.0;
}

std::vector<double> RadiusDistribution::sample(std::size_t count, std::uint64_t seed,
                                               std::uint64_t salt) const {
  validate();
  std::vector<double> r(count, radius);
  if (kind == Kind::bidisperse) {
    const auto n_large = static_cast<std::size_t>(std::llround(large_fraction * count));
    std::fill(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(n_large), large_radius);
  } else if (kind == Kind::lognormal) {
    for (std::size_t k = 0; k < count; ++k) {
      CounterRng rng(seed, StreamId::random_insertion, k, 1, salt);
      r[k] = radius * std::exp(sigma * rng.normal());
    }
  }
  return r;
}

double ParticleMass::of_radius(double r) const {
  return per_volume ? value * kSphereVolumeFactor * r * r * r : value;
}

void insert_random(System& system, std::size_t count, const RadiusDistribution& radii, int species,
                   const ParticleMass& mass, std::uint64_t seed, const InsertionOptions& options) {
  ParticleData& p = system.particles;
  const Box& box = system.box;
  if (count == 0) return;
  if (p.n_ghost() != 0)
    throw Error("cannot insert particles while ghosts exist", kWhere,
                "insert before the first neighbour-list build");
  if (species < 0 || (system.species.size() > 0 && species >= system.species.size()))
    throw Error(
        fmt::format("species index {} is not defined ({} species)", species, system.species.size()),
        kWhere);
  if (!finite_positive(mass.value))
    throw Error(fmt::format("{} {} must be positive", mass.per_volume ? "mass density" : "mass",
                            mass.value),
                kWhere);
  if (options.max_attempts_per_sphere == 0)
    throw Error("max_attempts_per_sphere must be at least 1", kWhere);
  radii.validate();

  const std::int64_t first_tag = p.next_tag();
  const auto salt = static_cast<std::uint64_t>(first_tag);
  std::vector<double> r = radii.sample(count, seed, salt);
  if (options.largest_first) std::stable_sort(r.begin(), r.end(), std::greater<>());

  const InsertionRegion region = options.region.value_or(InsertionRegion{box.lo(), box.hi()});
  for (int d = 0; d < 3; ++d)
    if (!(region.lo[d] >= box.lo()[d] && region.hi[d] <= box.hi()[d] &&
          region.lo[d] < region.hi[d]))
      throw Error(fmt::format("insertion region [{}, {}) along {} must be a non-empty part of the "
                              "box [{}, {})",
                              region.lo[d], region.hi[d], "xyz"[d], box.lo()[d], box.hi()[d]),
                  kWhere);
  // A sphere must lie wholly inside the region, except along a periodic axis it spans.
  std::array<bool, 3> keep_off_faces{};
  for (int d = 0; d < 3; ++d)
    keep_off_faces[d] =
        !box.periodic(d) || region.lo[d] > box.lo()[d] || region.hi[d] < box.hi()[d];
  const double r_max_new = *std::max_element(r.begin(), r.end());
  for (int d = 0; d < 3; ++d)
    if (keep_off_faces[d] && 2.0 * r_max_new > region.hi[d] - region.lo[d])
      throw Error(fmt::format("a sphere of radius {} does not fit in the insertion region, which "
                              "is {} wide along {}",
                              r_max_new, region.hi[d] - region.lo[d], "xyz"[d]),
                  kWhere);

  const std::size_t n_existing = p.n_local();
  double r_max_all = r_max_new;
  for (std::size_t i = 0; i < n_existing; ++i) r_max_all = std::max(r_max_all, p.radius[i]);
  // The minimum image finds an overlap only when no contact distance exceeds half the box.
  for (int d = 0; d < 3; ++d)
    if (box.periodic(d) && r_max_new + r_max_all > 0.5 * box.length(d))
      throw Error(fmt::format("periodic box length {} along {} is too short for spheres of radius "
                              "{}: it must be at least twice the largest contact distance",
                              box.length(d), "xyz"[d], r_max_new),
                  kWhere, "make the box larger");

  // Requested packing fraction of the region, for the error message.
  double volume = 0.0;
  for (const double ri : r) volume += kSphereVolumeFactor * ri * ri * ri;
  for (std::size_t i = 0; i < n_existing; ++i) {
    bool inside = true;
    for (int d = 0; d < 3; ++d)
      inside = inside && p.x[i][d] >= region.lo[d] && p.x[i][d] < region.hi[d];
    if (inside) volume += kSphereVolumeFactor * p.radius[i] * p.radius[i] * p.radius[i];
  }
  const Vec3 region_size = region.hi - region.lo;
  const double target_phi = volume / (region_size.x * region_size.y * region_size.z);

  std::vector<double> all_radii(p.radius.begin(),
                                p.radius.begin() + static_cast<std::ptrdiff_t>(n_existing));
  all_radii.insert(all_radii.end(), r.begin(), r.end());
  MultiLevelGrid grid(box, all_radii);
  for (std::size_t i = 0; i < n_existing; ++i) grid.add(p.x[i], p.radius[i]);

  std::vector<Vec3> placed(count);
  std::uint64_t attempt = 0;
  for (std::size_t k = 0; k < count; ++k) {
    Vec3 lo, width;
    for (int d = 0; d < 3; ++d) {
      const double margin = keep_off_faces[d] ? r[k] : 0.0;
      lo[d] = region.lo[d] + margin;
      width[d] = region_size[d] - 2.0 * margin;
    }
    bool done = false;
    for (std::size_t tries = 0; tries < options.max_attempts_per_sphere; ++tries) {
      CounterRng rng(seed, StreamId::random_insertion, attempt++, 0, salt);
      Vec3 x;
      for (int d = 0; d < 3; ++d) x[d] = lo[d] + width[d] * rng.uniform();
      if (grid.overlaps(x, r[k])) continue;
      grid.add(x, r[k]);
      placed[k] = x;
      done = true;
      break;
    }
    if (!done)
      throw Error(fmt::format("placed {} of {} spheres before giving up after {} failed "
                              "attempts in a row: packing fraction {:.3g} is too high for random "
                              "insertion (nothing was added)",
                              k, count, options.max_attempts_per_sphere, target_phi),
                  kWhere,
                  "use a larger region or box, or insert fewer spheres; for a dense packing "
                  "use a lattice, or insert at a lower packing fraction and compress the box");
  }

  for (std::size_t k = 0; k < count; ++k)
    p.add(placed[k], {}, mass.of_radius(r[k]), r[k], species,
          first_tag + static_cast<std::int64_t>(k));
}

double box_length_for_packing_fraction(std::size_t n, double mean_radius_cubed, double phi) {
  if (!(phi > 0.0 && phi < 1.0))
    throw Error(fmt::format("packing fraction {} must lie in (0, 1)", phi), kWhere);
  if (!finite_positive(mean_radius_cubed))
    throw Error(fmt::format("mean r^3 = {} must be positive", mean_radius_cubed), kWhere);
  return std::cbrt(static_cast<double>(n) * kSphereVolumeFactor * mean_radius_cubed / phi);
}

}  // namespace mesopart
