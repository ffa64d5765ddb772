#include "mesopart/analysis/rdf.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "mesopart/core/error.hpp"
#include "mesopart/neighbor/cell_grid.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart {

namespace {

constexpr const char* kStateTag = "RdfAccumulator/1";

double shell_volume(double r_lo, double r_hi) {
  return 4.0 / 3.0 * std::numbers::pi * (r_hi * r_hi * r_hi - r_lo * r_lo * r_lo);
}

}  // namespace

RdfAccumulator::RdfAccumulator(double r_max, int n_bins, int n_species,
                               std::vector<std::string> species_names)
    : r_max_(r_max),
      n_bins_(n_bins),
      n_species_(n_species),
      species_names_(std::move(species_names)) {
  if (!(r_max > 0) || !std::isfinite(r_max))
    throw Error(fmt::format("r_max = {} must be positive and finite", r_max), "rdf");
  if (n_bins <= 0) throw Error(fmt::format("bins = {} must be positive", n_bins), "rdf");
  if (n_species <= 0)
    throw Error(fmt::format("the number of species is {}: it must be positive", n_species), "rdf");
  if (species_names_.empty())
    for (int a = 0; a < n_species; ++a) species_names_.push_back(std::to_string(a));
  if (static_cast<int>(species_names_.size()) != n_species)
    throw Error(
        fmt::format("{} species names given for {} species", species_names_.size(), n_species),
        "rdf");
  for (int a = 0; a < n_species; ++a)
    for (int b = 0; b < a; ++b)
      if (species_names_[a] == species_names_[b])
        throw Error(fmt::format("species name '{}' appears twice", species_names_[a]), "rdf",
                    "the names label the CSV columns, so they must differ");
  reset();
}

void RdfAccumulator::reset() {
  counts_.assign(static_cast<std::size_t>(n_pair_kinds()) * n_bins_, 0);
  ideal_pair_density_sum_.assign(n_pair_kinds() + 1, 0.0);
  particle_count_sum_.assign(n_species_ + 1, 0.0);
  frames_ = 0;
}

int RdfAccumulator::pair_index(int a, int b) const {
  if (a > b) std::swap(a, b);
  // Rows a = 0 .. a-1 of the upper triangle hold n, n-1, ... entries.
  return a * n_species_ - a * (a - 1) / 2 + (b - a);
}

void RdfAccumulator::check_species(int a, int b) const {
  if (a < 0 || a >= n_species_ || b < 0 || b >= n_species_)
    throw Error(fmt::format("species pair ({}, {}) is out of range: there are {} species", a, b,
                            n_species_),
                "rdf");
}

void RdfAccumulator::add_frame(const Box& box, std::span<const Vec3> x,
                               std::span<const int> species) {
  if (x.size() != species.size())
    throw Error(
        fmt::format("rdf frame has {} positions but {} species entries", x.size(), species.size()),
        "rdf");
  if (x.size() >= std::numeric_limits<std::uint32_t>::max())
    throw Error(fmt::format("rdf frame has {} particles: too many", x.size()), "rdf");
  double shortest_periodic = std::numeric_limits<double>::infinity();
  for (int d = 0; d < 3; ++d)
    if (box.periodic(d)) shortest_periodic = std::min(shortest_periodic, box.length(d));
  if (r_max_ > 0.5 * shortest_periodic)
    throw Error(fmt::format("rdf r_max = {} exceeds half the shortest periodic box length; "
                            "the largest allowed is {}",
                            r_max_, 0.5 * shortest_periodic),
                "rdf",
                "beyond L/2 the minimum image is no longer unique; lower r_max or use a "
                "larger box");

  const std::size_t n = x.size();
  std::vector<std::int64_t> per_species(n_species_, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (species[i] < 0 || species[i] >= n_species_)
      throw Error(fmt::format("particle {} has species {}, but the rdf was set up for {}", i,
                              species[i], n_species_),
                  "rdf");
    ++per_species[species[i]];
    if (!std::isfinite(x[i].x) || !std::isfinite(x[i].y) || !std::isfinite(x[i].z))
      throw Error(
          fmt::format("particle {} is at ({}, {}, {}): not finite", i, x[i].x, x[i].y, x[i].z),
          "rdf");
  }

  // Fold the positions into the box on periodic axes, so the grid with no ghost margin holds
  // them all and a pair in adjacent cells (wrapping round) is found by the minimum image.
  std::vector<Vec3> folded(x.begin(), x.end());
  for (auto& p : folded) {
    Image ignored{0, 0, 0};
    box.wrap(p, ignored);
  }
  CellGrid grid;
  grid.build(folded, n, box, r_max_, 0.0);

  // Folded positions differ by less than L per axis, so the minimum image is at most one
  // shift; a compare is much cheaper than nearbyint. Bounded axes never shift (half = inf).
  Vec3 length, half_length;
  for (int d = 0; d < 3; ++d) {
    length[d] = box.length(d);
    half_length[d] =
        box.periodic(d) ? 0.5 * box.length(d) : std::numeric_limits<double>::infinity();
  }
  std::vector<int> pair_of_species(static_cast<std::size_t>(n_species_) * n_species_);
  for (int a = 0; a < n_species_; ++a)
    for (int b = 0; b < n_species_; ++b)
      pair_of_species[static_cast<std::size_t>(a) * n_species_ + b] = pair_index(a, b) * n_bins_;
  const double r_max2 = r_max_ * r_max_;
  const double inv_dr = n_bins_ / r_max_;
  const int dims[3] = {grid.cells(0), grid.cells(1), grid.cells(2)};
  const auto& start = grid.start();
  // Copies in cell order, so the pair loop below reads memory contiguously.
  std::vector<Vec3> cell_x(n);
  std::vector<int> cell_species(n);
  for (std::size_t k = 0; k < n; ++k) {
    cell_x[k] = folded[grid.order()[k]];
    cell_species[k] = species[grid.order()[k]];
  }
  const int n_cells = grid.n_cells();
  const std::size_t hist_size = counts_.size();

  // Each thread fills its own histogram; the counts are integers, so the merged result does
  // not depend on the number of threads. Small frames stay serial: thread start-up and
  // merging would cost more than the pairs.
  [[maybe_unused]] const bool parallel = n >= 20000;
#ifdef MESOPART_HAVE_OPENMP
#pragma omp parallel if (parallel)
#endif
  {
    std::vector<std::uint64_t> hist(hist_size, 0);
    auto count_pair = [&](std::uint32_t i, std::uint32_t j) {
      Vec3 d = cell_x[j] - cell_x[i];
      for (int k = 0; k < 3; ++k) {
        if (d[k] > half_length[k]) {
          d[k] -= length[k];
        } else if (d[k] < -half_length[k]) {
          d[k] += length[k];
        }
      }
      const double r2 = norm2(d);
      if (r2 >= r_max2) return;
      const int bin = std::min(static_cast<int>(std::sqrt(r2) * inv_dr), n_bins_ - 1);
      hist[pair_of_species[static_cast<std::size_t>(cell_species[i]) * n_species_ +
                           cell_species[j]] +
           bin] += 1;
    };
#ifdef MESOPART_HAVE_OPENMP
#pragma omp for schedule(dynamic, 16)
#endif
    for (int c = 0; c < n_cells; ++c) {
      const int cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
      std::array<int, 3> nx{}, ny{}, nz{};
      const int kx = axis_neighbours(cx, dims[0], box.periodic(0), nx);
      const int ky = axis_neighbours(cy, dims[1], box.periodic(1), ny);
      const int kz = axis_neighbours(cz, dims[2], box.periodic(2), nz);
      for (int iz = 0; iz < kz; ++iz)
        for (int iy = 0; iy < ky; ++iy)
          for (int ix = 0; ix < kx; ++ix) {
            const int other = grid.cell_index(nx[ix], ny[iy], nz[iz]);
            // Adjacency is symmetric, so each pair of distinct cells is taken from the lower.
            if (other < c) continue;
            for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
              const std::uint32_t j0 = other == c ? i + 1 : start[other];
              for (std::uint32_t j = j0; j < start[other + 1]; ++j) count_pair(i, j);
            }
          }
    }
#ifdef MESOPART_HAVE_OPENMP
#pragma omp critical(mesopart_rdf_merge)
#endif
    for (std::size_t k = 0; k < hist_size; ++k) counts_[k] += hist[k];
  }

  const double volume = box.volume();
  for (int a = 0; a < n_species_; ++a) {
    const double na = static_cast<double>(per_species[a]);
    particle_count_sum_[a] += na;
    for (int b = a; b < n_species_; ++b) {
      const double nb = static_cast<double>(per_species[b]);
      const double pairs = a == b ? 0.5 * na * (na - 1.0) : na * nb;
      ideal_pair_density_sum_[pair_index(a, b)] += pairs / volume;
    }
  }
  const double n_all = static_cast<double>(n);
  particle_count_sum_[n_species_] += n_all;
  ideal_pair_density_sum_[n_pair_kinds()] += 0.5 * n_all * (n_all - 1.0) / volume;
  ++frames_;
}

std::vector<double> RdfAccumulator::r() const {
  std::vector<double> centres(n_bins_);
  for (int k = 0; k < n_bins_; ++k) centres[k] = (k + 0.5) * bin_width();
  return centres;
}

std::vector<double> RdfAccumulator::normalised(const std::vector<std::uint64_t>& counts,
                                               double ideal_pair_density_sum) const {
  std::vector<double> g(n_bins_, 0.0);
  if (!(ideal_pair_density_sum > 0)) return g;
  const double dr = bin_width();
  for (int k = 0; k < n_bins_; ++k)
    g[k] = static_cast<double>(counts[k]) /
           (ideal_pair_density_sum * shell_volume(k * dr, (k + 1) * dr));
  return g;
}

std::vector<std::uint64_t> RdfAccumulator::pair_counts(int a, int b) const {
  check_species(a, b);
  const auto first = counts_.begin() + static_cast<std::ptrdiff_t>(pair_index(a, b)) * n_bins_;
  return {first, first + n_bins_};
}

std::vector<double> RdfAccumulator::g(int a, int b) const {
  return normalised(pair_counts(a, b), ideal_pair_density_sum_[pair_index(a, b)]);
}

std::vector<double> RdfAccumulator::g_total() const {
  std::vector<std::uint64_t> total(n_bins_, 0);
  for (int p = 0; p < n_pair_kinds(); ++p)
    for (int k = 0; k < n_bins_; ++k)
      total[k] += counts_[static_cast<std::size_t>(p) * n_bins_ + k];
  return normalised(total, ideal_pair_density_sum_[n_pair_kinds()]);
}

std::vector<double> RdfAccumulator::coordination(int a, int b) const {
  check_species(a, b);
  const auto counts = pair_counts(a, b);
  std::vector<double> n(n_bins_, 0.0);
  const double centres = particle_count_sum_[a];
  if (!(centres > 0)) return n;
  // An unordered a-a pair puts one neighbour around each of its two members.
  const double per_pair = a == b ? 2.0 : 1.0;
  double running = 0.0;
  for (int k = 0; k < n_bins_; ++k) {
    running += per_pair * static_cast<double>(counts[k]);
    n[k] = running / centres;
  }
  return n;
}

std::vector<double> RdfAccumulator::coordination_total() const {
  std::vector<double> n(n_bins_, 0.0);
  const double centres = particle_count_sum_[n_species_];
  if (!(centres > 0)) return n;
  double running = 0.0;
  for (int k = 0; k < n_bins_; ++k) {
    for (int p = 0; p < n_pair_kinds(); ++p)
      running += 2.0 * static_cast<double>(counts_[static_cast<std::size_t>(p) * n_bins_ + k]);
    n[k] = running / centres;
  }
  return n;
}

CsvTable RdfAccumulator::table() const {
  std::vector<std::string> columns{"r", "g_total"};
  std::vector<std::vector<double>> data{r(), g_total()};
  for (int a = 0; a < n_species_; ++a)
    for (int b = a; b < n_species_; ++b) {
      columns.push_back(fmt::format("g_{}_{}", species_names_[a], species_names_[b]));
      data.push_back(g(a, b));
    }
  columns.push_back("n_total");
  data.push_back(coordination_total());
  for (int a = 0; a < n_species_; ++a)
    for (int b = 0; b < n_species_; ++b) {
      columns.push_back(fmt::format("n_{}_{}", species_names_[a], species_names_[b]));
      data.push_back(coordination(a, b));
    }
  CsvTable table(columns);
  std::vector<double> row(columns.size());
  for (int k = 0; k < n_bins_; ++k) {
    for (std::size_t c = 0; c < columns.size(); ++c) row[c] = data[c][k];
    table.add_row(row);
  }
  return table;
}

void RdfAccumulator::save_state(ByteWriter& out) const {
  out.put_string(kStateTag);
  out.put(r_max_);
  out.put(n_bins_);
  out.put(n_species_);
  for (const auto& name : species_names_) out.put_string(name);
  out.put_vector(counts_);
  out.put_vector(ideal_pair_density_sum_);
  out.put_vector(particle_count_sum_);
  out.put(frames_);
}

void RdfAccumulator::load_state(ByteReader& in) {
  if (in.get_string() != kStateTag)
    throw Error("the saved state is not an rdf accumulator's", "rdf checkpoint",
                "the checkpoint lists its observers in another order than the input");
  const auto r_max = in.get<double>();
  const auto n_bins = in.get<int>();
  const auto n_species = in.get<int>();
  if (r_max != r_max_ || n_bins != n_bins_ || n_species != n_species_)
    throw Error(fmt::format("the saved rdf has r_max = {}, {} bins, {} species; this one has "
                            "r_max = {}, {} bins, {} species",
                            r_max, n_bins, n_species, r_max_, n_bins_, n_species_),
                "rdf checkpoint", "resume with the rdf settings the run was started with");
  for (int a = 0; a < n_species; ++a) {
    const std::string name = in.get_string();
    if (name != species_names_[a])
      throw Error(fmt::format("the saved rdf names species {} '{}', this one '{}'", a, name,
                              species_names_[a]),
                  "rdf checkpoint");
  }
  auto counts = in.get_vector<std::uint64_t>();
  auto ideal = in.get_vector<double>();
  auto particles = in.get_vector<double>();
  const auto frames = in.get<std::uint64_t>();
  if (counts.size() != counts_.size() || ideal.size() != ideal_pair_density_sum_.size() ||
      particles.size() != particle_count_sum_.size())
    throw Error("the saved rdf sums have the wrong sizes", "rdf checkpoint",
                "the checkpoint is corrupt or from another version");
  counts_ = std::move(counts);
  ideal_pair_density_sum_ = std::move(ideal);
  particle_count_sum_ = std::move(particles);
  frames_ = frames;
}

}  // namespace mesopart
