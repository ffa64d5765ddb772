#include "mesopart/analysis/linear_fit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

void check_inputs(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw Error(fmt::format("line fit got {} x values but {} y values", x.size(), y.size()),
                "fit_line");
  if (x.size() < 2)
    throw Error(fmt::format("line fit needs at least 2 points, got {}", x.size()), "fit_line");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw Error(fmt::format("line fit point {} is ({}, {}): not finite", i, x[i], y[i]),
                  "fit_line");
}

// The shared core: weights w_i (all 1 for the unweighted fit). Centring x on its weighted
// mean makes the slope and intercept independent, which keeps the sums well conditioned.
LineFit fit_weighted(std::span<const double> x, std::span<const double> y,
                     std::span<const double> w, bool errors_from_residuals) {
  const std::size_t n = x.size();
  double sw = 0, swx = 0, swy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sw += w[i];
    swx += w[i] * x[i];
    swy += w[i] * y[i];
  }
  const double x_mean = swx / sw, y_mean = swy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - x_mean;
    sxx += w[i] * dx * dx;
    sxy += w[i] * dx * (y[i] - y_mean);
  }
  if (!(sxx > 0))
    throw Error(fmt::format("line fit: all {} x values equal {}", n, x[0]), "fit_line",
                "a slope needs at least two distinct x values");
  LineFit fit;
  fit.n_points = n;
  fit.slope = sxy / sxx;
  fit.intercept = y_mean - fit.slope * x_mean;
  for (std::size_t i = 0; i < n; ++i) {
    const double res = y[i] - fit(x[i]);
    fit.chi2 += w[i] * res * res;
  }
  // var(slope) = s2/Sxx, var(intercept) = s2 (1/Sw + xbar^2/Sxx), where s2 is the variance
  // of unit weight: 1 for absolute sigmas, the residual estimate chi2/(n-2) otherwise.
  double s2 = 1.0;
  if (errors_from_residuals)
    s2 = n > 2 ? fit.chi2 / (n - 2.0) : std::numeric_limits<double>::quiet_NaN();
  fit.slope_error = std::sqrt(s2 / sxx);
  fit.intercept_error = std::sqrt(s2 * (1.0 / sw + x_mean * x_mean / sxx));
  return fit;
}

}  // namespace

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  check_inputs(x, y);
  const std::vector<double> ones(x.size(), 1.0);
  return fit_weighted(x, y, ones, true);
}

LineFit fit_line(std::span<const double> x, std::span<const double> y,
                 std::span<const double> sigma) {
  check_inputs(x, y);
  if (sigma.size() != x.size())
    throw Error(fmt::format("line fit got {} points but {} sigmas", x.size(), sigma.size()),
                "fit_line");
  std::vector<double> weights(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(sigma[i] > 0) || !std::isfinite(sigma[i]))
      throw Error(
          fmt::format("line fit sigma {} is {}: it must be positive and finite", i, sigma[i]),
          "fit_line");
    weights[i] = 1.0 / (sigma[i] * sigma[i]);
  }
  return fit_weighted(x, y, weights, false);
}

}  // namespace mesopart
