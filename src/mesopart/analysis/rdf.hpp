// RdfAccumulator: the radial distribution function g(r), total and per species pair, plus the
// running coordination numbers n(r), accumulated over frames. It sees only a Box and plain
// arrays, so it runs the same on a live simulation and on a saved trajectory.
//
// Pairs within r_max are found with a cell grid (O(N) per frame) and the minimum-image
// convention on periodic axes, so r_max may be at most half the shortest periodic length.
// Normalisation: the ideal-gas count of each shell with the exact shell volume
// (4 pi / 3)(r_hi^3 - r_lo^3) and each frame's own box volume and particle numbers:
//   g_ab(bin) = sum_f pairs_ab(f, bin) / (shell volume * sum_f P_ab(f)),
//   P_ab(f) = N_a N_b / V (a != b),  N_a (N_a - 1) / (2 V) (a == b, unordered pairs),
// i.e. a frame average weighted by the ideal pair count (a plain frame average when N and V
// stay fixed), which stays right when the box changes volume (barostat, compaction).
// Bounded (non-periodic) axes: NO edge correction is applied; shells that reach past a wall
// are normalised as if they lay wholly inside, so g(r) drops below 1 at distances comparable
// to the wall spacing.
// Coordination n_ab(r): the mean number of b particles within r of an a particle, counted
// directly from the pairs; it equals rho_b * integral_0^r g_ab 4 pi s^2 ds with
// rho_b = (N_b - delta_ab) / V for a fixed box. It is reported at each bin's outer edge.
#pragma once
#include <cstdint>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "mesopart/analysis/csv.hpp"
#include "mesopart/core/box.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

class RdfAccumulator {
 public:
  /// r_max > 0 and n_bins > 0. species_names has n_species entries, or is empty (the names
  /// are then "0", "1", ...); they name the CSV columns.
  RdfAccumulator(double r_max, int n_bins, int n_species,
                 std::vector<std::string> species_names = {});

  /// Adds every pair of one frame. x and species have one entry per particle; species in
  /// [0, n_species). Throws Error if r_max exceeds half the shortest periodic box length.
  void add_frame(const Box& box, std::span<const Vec3> x, std::span<const int> species);

  double r_max() const { return r_max_; }
  int n_bins() const { return n_bins_; }
  int n_species() const { return n_species_; }
  double bin_width() const { return r_max_ / n_bins_; }
  const std::vector<std::string>& species_names() const { return species_names_; }
  std::uint64_t frames() const { return frames_; }

  /// Bin centres.
  std::vector<double> r() const;
  /// g_ab(r) per bin (symmetric in a, b); zeros where no pair of that kind was ever possible.
  std::vector<double> g(int a, int b) const;
  std::vector<double> g_total() const;
  /// Mean number of b particles within each bin's outer edge of an a particle (not symmetric).
  std::vector<double> coordination(int a, int b) const;
  std::vector<double> coordination_total() const;
  /// Unordered pairs of species a, b counted in each bin, summed over frames.
  std::vector<std::uint64_t> pair_counts(int a, int b) const;

  /// Columns: r, g_total, g_<A>_<B> for every a <= b, n_total, n_<A>_<B> for every ordered
  /// (a, b) (the number of B around an A).
  CsvTable table() const;
  void write_csv(std::ostream& out) const { table().write(out); }

  /// Checkpoint support: the accumulated sums, so a resumed run continues exactly.
  void save_state(ByteWriter& out) const;
  /// Restores what save_state wrote; the settings (r_max, bins, species) must match.
  void load_state(ByteReader& in);
  void reset();

 private:
  int n_pair_kinds() const { return n_species_ * (n_species_ + 1) / 2; }
  /// Index of the unordered pair (a, b) in the triangular table of species pairs.
  int pair_index(int a, int b) const;
  void check_species(int a, int b) const;
  std::vector<double> normalised(const std::vector<std::uint64_t>& counts,
                                 double ideal_pair_density_sum) const;

  double r_max_;
  int n_bins_;
  int n_species_;
  std::vector<std::string> species_names_;
  // counts_[pair_index * n_bins + bin]: unordered pairs per bin, summed over frames.
  std::vector<std::uint64_t> counts_;
  // Per pair kind, sum over frames of P_ab(f) (see the header comment); the last entry is the
  // same for all particles, N (N - 1) / (2 V).
  std::vector<double> ideal_pair_density_sum_;
  // Per species, sum over frames of N_a; the last entry is the total N.
  std::vector<double> particle_count_sum_;
  std::uint64_t frames_ = 0;
};

}  // namespace mesopart
