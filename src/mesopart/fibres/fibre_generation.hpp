// Fibre configurations for the network analyses: interpenetrable (soft-core) random fibres at a
// given count or eta, and overlap-free fibres by random sequential insertion (RSA), with axes
// from an orientation distribution of chosen nematic order S2 about a director and lengths from
// a fixed, uniform or lognormal distribution. Everything is drawn from CounterRng with
// StreamId::fibre_generation, keyed by (seed, realisation, fibre index), so a set is reproduced
// bit for bit from those numbers.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mesopart/core/box.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

/// <P2>(kappa) of the Maier-Saupe distribution p(u) ~ exp(kappa P2(u.n)) on the sphere:
/// 0 at kappa = 0, increasing, to 1 as kappa -> +inf and -1/2 as kappa -> -inf. Any finite kappa
/// (no overflow: the closed forms are written in exp(-|kappa|) and Dawson's integral).
double maier_saupe_s2(double kappa);
/// The kappa with maier_saupe_s2(kappa) = s2, for s2 in (-1/2, 1) (kappa < 0 for s2 < 0: axes
/// crowd towards the plane normal to n). The root of the monotone 1-D equation, bisected to a
/// relative 1e-14 in kappa (|residual| ~1e-15). Throws Error for s2 outside (-1/2, 1).
double maier_saupe_kappa(double s2);
/// <P2> of axes uniform on the spherical cap of half angle theta_c about n (both senses):
/// cos(theta_c) (1 + cos(theta_c)) / 2. theta_c in (0, pi/2], else Error.
double cone_s2(double theta_c);
/// The inverse of cone_s2: theta_c = arccos((sqrt(1 + 8 s2) - 1) / 2) for s2 in [0, 1) (a cone
/// cannot make s2 < 0; s2 = 0 is the hemisphere, i.e. isotropic). Else Error.
double cone_angle_for_s2(double s2);

/// How fibre axes are drawn, about a director n (normalised here; default z). Build one with the
/// named constructors. u and -u are the same fibre; the samplers give both senses equally.
struct OrientationDistribution {
  enum class Kind { isotropic, aligned, cone, maier_saupe };
  Kind kind = Kind::isotropic;
  Vec3 director{0.0, 0.0, 1.0};
  double cone_angle = 0.0;  ///< cone: theta_c in (0, pi/2]
  double kappa = 0.0;       ///< maier_saupe: the coupling giving the asked S2

  static OrientationDistribution isotropic();
  /// Every axis along n (S2 = 1).
  static OrientationDistribution aligned(const Vec3& director = {0.0, 0.0, 1.0});
  /// Uniform on the cap |u.n| >= cos(theta_c).
  static OrientationDistribution cone(double theta_c, const Vec3& director = {0.0, 0.0, 1.0});
  /// The cone whose S2 is s2 (cone_angle_for_s2).
  static OrientationDistribution cone_with_s2(double s2, const Vec3& director = {0.0, 0.0, 1.0});
  /// p(u) ~ exp(kappa P2(u.n)) with kappa = maier_saupe_kappa(s2).
  static OrientationDistribution maier_saupe(double s2, const Vec3& director = {0.0, 0.0, 1.0});

  /// Throws Error naming the parameter when it is out of range.
  void validate() const;
  /// The ensemble <P2(u.n)>: 0, 1, cone_s2(theta_c) or maier_saupe_s2(kappa).
  double s2() const;
  /// One axis (unit vector), exactly from the distribution: inverse CDF (isotropic, cone) or
  /// rejection (Maier-Saupe: an exponential envelope for kappa > 0, a half-normal or uniform one
  /// for kappa < 0; both accept at least about half the proposals).
  Vec3 sample(CounterRng& rng) const;
};

/// Fibre lengths L (tip to tip). Every L is >= D: fixed and uniform lengths below D are refused
/// at validation; lognormal draws below D are redrawn (the distribution is truncated at D, and
/// mean_length() is the exact mean of the truncated one).
struct LengthDistribution {
  enum class Kind { fixed, uniform, lognormal };
  Kind kind = Kind::fixed;
  double length = 10.0;         ///< fixed: L
  double min = 0.0, max = 0.0;  ///< uniform: L in [min, max]
  double mean = 0.0, sd = 0.0;  ///< lognormal: mean and standard deviation of L (untruncated)

  static LengthDistribution fixed(double length);
  static LengthDistribution uniform(double min, double max);
  static LengthDistribution lognormal(double mean, double sd);

  /// Throws Error naming the parameter when it is out of range for fibres of diameter d
  /// (L < D, a lognormal whose median is below D: more than half of its draws would be redrawn).
  void validate(double diameter) const;
  /// The exact mean of L as sampled (for the lognormal, truncated at D).
  double mean_length(double diameter) const;
  /// The exact mean fibre volume pi D^2 (<L> - D) / 4 + pi D^3 / 6 (v is linear in L).
  double mean_volume(double diameter) const;
  /// The largest L it can draw; infinity for the lognormal.
  double max_length() const;
  /// One L >= diameter.
  double sample(CounterRng& rng, double diameter) const;
};

/// What the fibres are: one diameter, and the length and axis distributions.
struct FibreRecipe {
  double diameter = 1.0;
  LengthDistribution lengths = LengthDistribution::fixed(10.0);
  OrientationDistribution orientations = OrientationDistribution::isotropic();

  void validate() const;  ///< D > 0 and finite, then the two distributions
};

/// How many fibres: a count, or a volume measure x with N = round(x V / <v>), V the box volume
/// and <v> = recipe.lengths.mean_volume(D) the exact mean fibre volume. For soft-core fibres x is
/// eta = (number density) <v> (the "reduced density" of continuum percolation, not a volume
/// fraction: overlapping volume is counted twice); for overlap-free fibres it is the volume
/// fraction phi (the same formula, and then the true fraction up to the length sampling).
struct FibreAmount {
  enum class Kind { count, volume_measure };
  Kind kind = Kind::count;
  std::size_t count = 0;
  double measure = 0.0;  ///< eta (soft core) or phi (overlap-free)

  static FibreAmount of_count(std::size_t n) { return {Kind::count, n, 0.0}; }
  static FibreAmount of_measure(double eta_or_phi) { return {Kind::volume_measure, 0, eta_or_phi}; }
};

/// N = round(measure V / <v>), refused (Error) when it is 0 or above max_generated_fibres.
/// `name` ("eta" or "phi") is the parameter named in the message.
std::size_t fibre_count_for_measure(const Box& box, const FibreRecipe& recipe, double measure,
                                    const char* name);

/// Above this many fibres a request is refused before anything is allocated.
inline constexpr double max_generated_fibres = 1e8;
/// The peak memory, in bytes, that generating `count` fibres takes (the returned set included),
/// for a memory check before the call (simulation/run_bounds require_memory): ~100 bytes a
/// fibre for soft-core fibres, ~220 for overlap-free ones (the cell grid and the draws).
double fibre_generation_bytes(double count, bool overlap_free);

/// The densest known packing fraction of spherocylinders of aspect ratio L/D (aligned hexagonal
/// layers whose caps nest, as fcc stacks spheres): (pi/4 l + pi/6 D) / (sqrt(3)/2 (l + sqrt(2/3)
/// D)) with l = L - D; pi/sqrt(18) = 0.7405 for spheres, -> pi/sqrt(12) = 0.9069 for long rods.
double spherocylinder_close_packing(double aspect_ratio);

/// Interpenetrable fibres: N centres uniform in the box (on every axis, bounded ones included:
/// there a fibre may poke out through the face), axes and lengths from the recipe. N from
/// `amount` (count, or eta). Fibre k draws from CounterRng(seed, fibre_generation, realisation,
/// k, purpose), purpose 0 = length, 1 = axis, 2 = centre, so fibre k is the same whatever N is.
/// Throws Error on bad input (see FibreRecipe::validate, zero fibres, a periodic box not longer
/// than the longest fibre drawn, N above max_generated_fibres).
FibreSet soft_core_fibres(const Box& box, const FibreRecipe& recipe, const FibreAmount& amount,
                          std::uint64_t seed, std::uint64_t realisation);

struct OverlapFreeOptions {
  /// Consecutive rejected centres for one fibre before the insertion gives up with an Error.
  std::uint64_t max_attempts_per_fibre = 10000;
  /// When a fibre finds no place: false, throw Error (the target is not reachable); true, stop
  /// and return the fibres placed so far (fill to the stall: the densest start this gives).
  bool keep_when_stalled = false;
};

/// Random sequential insertion of overlap-free fibres: the N lengths and axes are drawn first
/// (as for soft_core_fibres, so they follow the asked distributions exactly, whatever the
/// density), then the fibres are placed longest first (ties by index); fibre k tries centres
/// CounterRng(seed, fibre_generation, realisation, k, 2 + 4 m), m = 0, 1, ..., and keeps the
/// first whose surface gap to every fibre already placed, through every periodic image, is > 0
/// (closest_points of the axis segments; an incremental cell grid of cells >= L_max makes each
/// test O(1) on average). On a bounded axis a fibre lies wholly inside the box. N from `amount`
/// (count, or phi). Returns the fibres in index order, centres folded into the box.
/// Refused before any work (Error): what soft_core_fibres refuses, and phi >= 0.99 times
/// spherocylinder_close_packing(L_max / D). Throws Error, naming the phi reached, the attempts
/// made and what to change, when a fibre finds no place in max_attempts_per_fibre tries (unless
/// options.keep_when_stalled: then the fibres placed until then, fewer than asked).
FibreSet overlap_free_fibres(const Box& box, const FibreRecipe& recipe, const FibreAmount& amount,
                             std::uint64_t seed, std::uint64_t realisation,
                             const OverlapFreeOptions& options = {});

}  // namespace mesopart
