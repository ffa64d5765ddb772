#include "mesopart/fibres/percolation_threshold.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/first_wrapping.hpp"

namespace mesopart {

WrapCriterion wrap_criterion_from_name(const std::string& name, const std::string& where) {
  if (name == "x") return WrapCriterion::x;
  if (name == "y") return WrapCriterion::y;
  if (name == "z") return WrapCriterion::z;
  if (name == "any") return WrapCriterion::any;
  if (name == "axes") return WrapCriterion::axes;
  throw Error(fmt::format("wrapping criterion '{}' is not x, y, z, any or axes", name), where,
              "axes pools the wraps along x, y and z (the default); any takes the first wrap "
              "along any axis");
}

const char* wrap_criterion_name(WrapCriterion c) {
  switch (c) {
    case WrapCriterion::x: return "x";
    case WrapCriterion::y: return "y";
    case WrapCriterion::z: return "z";
    case WrapCriterion::any: return "any";
    case WrapCriterion::axes: return "axes";
  }
  return "?";
}

ThresholdFit extrapolate_threshold(const std::vector<double>& box_lengths,
                                   const std::vector<double>& eta_half,
                                   const std::vector<double>& errors, double nu) {
  const std::size_t n = box_lengths.size();
  if (eta_half.size() != n || errors.size() != n)
    throw Error("box lengths, thresholds and errors of different lengths", "percolation fit");
  if (n < 2)
    throw Error(fmt::format("{} box size(s): the extrapolation needs at least two", n),
                "percolation fit", "give several box lengths (--boxes 4,6,8,12)");
  if (!(nu > 0)) throw Error(fmt::format("nu = {} must be > 0", nu), "percolation fit");
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::vector<double> x(n), w(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!(errors[k] > 0) || !std::isfinite(errors[k]) || !std::isfinite(eta_half[k]))
      throw Error(fmt::format("box {:.6g}: threshold {} with error {}", box_lengths[k],
                              eta_half[k], errors[k]),
                  "percolation fit", "every box needs a finite threshold and a positive error");
    x[k] = std::pow(box_lengths[k], -1.0 / nu);
    w[k] = 1.0 / (errors[k] * errors[k]);
    sw += w[k];
    sx += w[k] * x[k];
    sy += w[k] * eta_half[k];
    sxx += w[k] * x[k] * x[k];
    sxy += w[k] * x[k] * eta_half[k];
  }
  const double det = sw * sxx - sx * sx;
  if (!(det > 0))
    throw Error("the box lengths are all the same: nothing to extrapolate", "percolation fit");
  ThresholdFit fit;
  fit.slope = (sw * sxy - sx * sy) / det;
  fit.eta_c = (sxx * sy - sx * sxy) / det;
  fit.error = std::sqrt(sxx / det);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = eta_half[k] - fit.eta_c - fit.slope * x[k];
    fit.chi2 += w[k] * r * r;
  }
  fit.ndf = static_cast<int>(n) - 2;
  if (fit.ndf > 0 && fit.chi2 > fit.ndf) fit.error *= std::sqrt(fit.chi2 / fit.ndf);
  return fit;
}

namespace {

/// The sample's value at quantile q in [0, 1] (linear between order statistics); +inf when it
/// falls among the censored ones.
double quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(sorted.size() - 1, lo + 1);
  const double f = pos - static_cast<double>(lo);
  if (!std::isfinite(sorted[hi])) return f == 0 ? sorted[lo] : HUGE_VAL;
  return sorted[lo] + f * (sorted[hi] - sorted[lo]);
}

void check_settings(const PercolationSweepSettings& s) {
  const char* where = "percolation sweep";
  if (s.box_lengths.empty()) throw Error("no box lengths", where);
  for (const double l : s.box_lengths)
    if (!(l > 0) || !std::isfinite(l))
      throw Error(fmt::format("box length {} must be positive", l), where);
  if (s.realisations < 10)
    throw Error(fmt::format("{} realisations per box: too few for a median with an error bar",
                            s.realisations),
                where, "use at least 10 (100 or more for a threshold to ~1%)");
  if (!(s.mean_volume > 0)) throw Error("the fibres' mean volume must be > 0", where);
  if (!(s.eta_max > 0) || !std::isfinite(s.eta_max))
    throw Error(fmt::format("eta_max = {} must be > 0", s.eta_max), where);
  if (s.curve_points < 2) throw Error("the R_L(eta) table needs at least 2 points", where);
  // Bounded cost: the sweep makes sum_k realisations * eta_max L_k^3 / <v> fibres.
  double fibres = 0;
  for (const double l : s.box_lengths)
    fibres += static_cast<double>(s.realisations) * s.eta_max * l * l * l / s.mean_volume;
  constexpr double kMaxFibres = 2e9;  // ~30 min on one core at ~1 microsecond per fibre
  if (fibres > kMaxFibres)
    throw Error(fmt::format("the sweep would generate {:.3g} fibres (realisations x eta_max L^3 "
                            "/ <v> over the boxes), more than {:.0g}",
                            fibres, kMaxFibres),
                where, "fewer realisations, smaller boxes or a lower eta_max");
}

}  // namespace

PercolationSweep sweep_percolation(const FibreSource& source,
                                   const PercolationSweepSettings& settings) {
  check_settings(settings);
  PercolationSweep sweep;
  const std::size_t nr = settings.realisations;
  const bool pooled = settings.criterion == WrapCriterion::axes;
  const std::size_t per = pooled ? 3 : 1;
  for (std::size_t k = 0; k < settings.box_lengths.size(); ++k) {
    BoxThreshold box;
    box.box_length = settings.box_lengths[k];
    const double volume = box.box_length * box.box_length * box.box_length;
    box.fibres_at_eta_max =
        static_cast<std::size_t>(std::ceil(settings.eta_max * volume / settings.mean_volume));
    const double eta_per_fibre = settings.mean_volume / volume;
    std::vector<double> samples(nr * per, HUGE_VAL);
    std::exception_ptr failure;
    const auto realisations = static_cast<std::int64_t>(nr);
#ifdef MESOPART_HAVE_OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
    for (std::int64_t r = 0; r < realisations; ++r) {
      try {
        const FibreSet fibres = source(box.box_length, box.fibres_at_eta_max,
                                       (static_cast<std::uint64_t>(k) << 32) |
                                           static_cast<std::uint64_t>(r));
        const FirstWrapping w = first_wrapping(fibres, settings.delta, true);
        const auto eta = [&](std::size_t count) {
          return count == FirstWrapping::never ? HUGE_VAL
                                               : static_cast<double>(count) * eta_per_fibre;
        };
        const auto at = static_cast<std::size_t>(r) * per;
        switch (settings.criterion) {
          case WrapCriterion::x: samples[at] = eta(w.axis[0]); break;
          case WrapCriterion::y: samples[at] = eta(w.axis[1]); break;
          case WrapCriterion::z: samples[at] = eta(w.axis[2]); break;
          case WrapCriterion::any: samples[at] = eta(w.any); break;
          case WrapCriterion::axes:
            for (int a = 0; a < 3; ++a) samples[at + static_cast<std::size_t>(a)] = eta(w.axis[a]);
            break;
        }
      } catch (...) {
#ifdef MESOPART_HAVE_OPENMP
#pragma omp critical(mesopart_percolation_failure)
#endif
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    std::sort(samples.begin(), samples.end());
    box.censored = static_cast<std::size_t>(
        std::count_if(samples.begin(), samples.end(), [](double v) { return !std::isfinite(v); }));
    if (3 * box.censored > samples.size())
      throw Error(fmt::format("box {:.6g}: {} of {} samples did not wrap by eta_max = {:.6g}",
                              box.box_length, box.censored, samples.size(), settings.eta_max),
                  "percolation sweep", "raise eta_max (--eta-max)");
    // One sigma of the median: the quantiles 1/2 -+ 1/(2 sqrt(n)), n the realisations (the
    // pooled axes of one realisation are not independent, so they do not shrink it).
    const double dq = 0.5 / std::sqrt(static_cast<double>(nr));
    box.eta_half = quantile(samples, 0.5);
    box.eta_half_error = 0.5 * (quantile(samples, 0.5 + dq) - quantile(samples, 0.5 - dq));
    if (box.censored == 0) {
      double sum = 0, sum2 = 0;
      for (const double v : samples) sum += v;
      box.eta_mean = sum / static_cast<double>(samples.size());
      for (const double v : samples) sum2 += (v - box.eta_mean) * (v - box.eta_mean);
      box.width = std::sqrt(sum2 / static_cast<double>(samples.size() - 1));
      box.eta_mean_error = box.width / std::sqrt(static_cast<double>(nr));
    } else {
      box.eta_mean = box.width = box.eta_mean_error = std::numeric_limits<double>::quiet_NaN();
    }
    for (std::size_t p = 0; p < settings.curve_points; ++p) {
      const double eta = settings.eta_max * static_cast<double>(p) /
                         static_cast<double>(settings.curve_points - 1);
      const auto below = std::upper_bound(samples.begin(), samples.end(), eta) - samples.begin();
      box.curve_eta.push_back(eta);
      box.curve_r.push_back(static_cast<double>(below) / static_cast<double>(samples.size()));
    }
    box.eta_star = std::move(samples);
    sweep.boxes.push_back(std::move(box));
  }
  if (sweep.boxes.size() >= 2) {
    std::vector<double> l, e, s;
    for (const BoxThreshold& b : sweep.boxes) {
      l.push_back(b.box_length);
      e.push_back(b.eta_half);
      s.push_back(b.eta_half_error);
    }
    sweep.fit = extrapolate_threshold(l, e, s, settings.nu);
  }
  return sweep;
}

}  // namespace mesopart
