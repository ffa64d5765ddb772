// The percolation threshold of soft-core (interpenetrable) fibres by finite-size scaling. For
// each cubic periodic box of edge L_k, many independent realisations each give the eta at which
// the network first wraps (first_wrapping.hpp); the eta_half(L) where the wrapping probability
// R_L crosses 1/2 is the median of those, and eta_half(L) = eta_c + a L^(-1/nu) (nu = 0.8765,
// the 3-D percolation exponent) is extrapolated to L -> infinity by a weighted straight line in
// L^(-1/nu), whose intercept is eta_c with its standard error.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

/// Which wrap counts: along x, y or z alone, along any axis first, or `axes`: x, y and z pooled
/// (three samples per realisation; the error bars still count one per realisation).
enum class WrapCriterion { x, y, z, any, axes };
WrapCriterion wrap_criterion_from_name(const std::string& name, const std::string& where);
const char* wrap_criterion_name(WrapCriterion c);

/// Makes one realisation: `count` fibres in a periodic cube of edge `box_length`, independent of
/// each other (so the first n are a realisation of n), keyed by `realisation`.
using FibreSource =
    std::function<FibreSet(double box_length, std::size_t count, std::uint64_t realisation)>;

struct PercolationSweepSettings {
  std::vector<double> box_lengths;  ///< cube edges, at least 2 for the extrapolation (3+ better)
  std::size_t realisations = 200;   ///< per box
  /// eta = n <v> / L^3 with <v> the fibres' mean volume (FibreSet::volume's formula, averaged
  /// over the length distribution exactly, not over a sample).
  double mean_volume = 0.0;
  double eta_max = 0.0;  ///< each realisation has eta_max L^3 / <v> fibres
  double delta = 0.0;    ///< connectivity distance
  WrapCriterion criterion = WrapCriterion::axes;
  double nu = 0.8765;
  std::size_t curve_points = 81;  ///< R_L(eta) tabulated on this many eta in [0, eta_max]
};

struct BoxThreshold {
  double box_length = 0.0;
  std::size_t fibres_at_eta_max = 0;
  std::vector<double> eta_star;  ///< per sample, sorted; +inf: did not wrap by eta_max
  std::size_t censored = 0;      ///< samples that did not wrap
  double eta_half = 0.0;         ///< median of eta_star: R_L(eta_half) = 1/2
  double eta_half_error = 0.0;   ///< from the order statistics n/2 -+ sqrt(n)/2 (one sigma)
  double eta_mean = 0.0;         ///< mean of eta_star (nan when some are censored)
  double eta_mean_error = 0.0;   ///< its standard error
  double width = 0.0;            ///< standard deviation of eta_star (nan when censored)
  std::vector<double> curve_eta, curve_r;  ///< R_L(eta) = fraction with eta_star <= eta
};

struct ThresholdFit {
  double eta_c = 0.0, error = 0.0;  ///< intercept at L^(-1/nu) = 0 and its standard error
  double slope = 0.0;               ///< a in eta_half = eta_c + a L^(-1/nu)
  double chi2 = 0.0;                ///< of the weighted fit, over ndf = points - 2
  int ndf = 0;
};

/// Straight line through (L^(-1/nu), eta_half) weighted by 1/error^2. Needs at least two box
/// lengths with finite, positive errors (Error otherwise). With ndf > 0 and chi2/ndf > 1 the
/// error is scaled by sqrt(chi2/ndf) (the scatter says more than the error bars).
ThresholdFit extrapolate_threshold(const std::vector<double>& box_lengths,
                                   const std::vector<double>& eta_half,
                                   const std::vector<double>& errors, double nu);

struct PercolationSweep {
  std::vector<BoxThreshold> boxes;
  ThresholdFit fit;
};

/// The whole sweep. Realisation r of box k is keyed by k * 2^32 + r, so every number is the same
/// for any thread count (realisations run in parallel with OpenMP). Throws Error when a setting
/// is out of range, or when more than a third of some box's samples did not wrap by eta_max
/// (the median would be unknown: raise eta_max).
PercolationSweep sweep_percolation(const FibreSource& source,
                                   const PercolationSweepSettings& settings);

}  // namespace mesopart
