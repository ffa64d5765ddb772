// Least-squares straight line y = slope * x + intercept, unweighted or weighted by 1/sigma^2,
// with the standard errors of both coefficients. Diffusion fits, virial slopes and other
// analyses share this one implementation (x is centred on its mean for round-off safety).
#pragma once
#include <cstddef>
#include <span>

namespace mesopart {

struct LineFit {
  double slope = 0.0;
  double intercept = 0.0;
  /// Standard errors. Unweighted: from the residual variance sum(res^2)/(n-2) (NaN when
  /// n == 2, where the residuals carry no information). Weighted: from the given sigmas
  /// alone; multiply by sqrt(reduced_chi2()) if the sigmas are only relative.
  double slope_error = 0.0;
  double intercept_error = 0.0;
  /// Sum of squared residuals (unweighted) or of (residual/sigma)^2 (weighted).
  double chi2 = 0.0;
  std::size_t n_points = 0;

  double reduced_chi2() const { return n_points > 2 ? chi2 / (n_points - 2.0) : 0.0; }
  double operator()(double x) const { return slope * x + intercept; }
};

/// Ordinary least squares. Throws Error if sizes differ, n < 2, a value is not finite, or
/// all x are equal.
LineFit fit_line(std::span<const double> x, std::span<const double> y);

/// Weighted least squares with weights 1/sigma_i^2 (sigma_i > 0 and finite, else Error).
LineFit fit_line(std::span<const double> x, std::span<const double> y,
                 std::span<const double> sigma);

}  // namespace mesopart
