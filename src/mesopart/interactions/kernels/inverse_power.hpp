// Inverse-power (soft-sphere) repulsion, pair_style "inverse_power":
//   U(r) = eps (sigma/r)^n - U(r_c),  F(r) = n eps (sigma/r)^n / r  for r < r_c.
// eps in energy units, sigma and r_c in length units; n >= 1 (integer n uses repeated
// multiplication — no pow() in the hot loop — which keeps n = 50 fast and exact).
#pragma once
#include <cmath>

namespace mesopart {

struct InversePower {
  struct Params {
    double epsilon = 0.0;
    double sigma2 = 1.0;  ///< sigma^2
    int n_int = 0;        ///< n when n is an integer, else 0
    double n = 12.0;
    double rcut = 0.0;
    double rcut2 = 0.0;
    double shift = 0.0;  ///< U(r_c) subtracted so U is continuous
  };
  static constexpr const char* name = "inverse_power";

  static Params make(double epsilon, double sigma, double n, double rcut, bool shift = true) {
    Params p;
    p.epsilon = epsilon;
    p.sigma2 = sigma * sigma;
    p.n = n;
    p.n_int = (n == std::floor(n) && n <= 1000) ? static_cast<int>(n) : 0;
    p.rcut = rcut;
    p.rcut2 = rcut * rcut;
    p.shift = 0.0;
    if (shift && rcut > 0) p.shift = epsilon * std::pow(sigma / rcut, n);
    return p;
  }

  /// (sigma/r)^n from s2 = sigma^2 / r^2.
  static double power(double s2, const Params& p) {
    if (p.n_int > 0) {
      // (s2)^(n/2): square-and-multiply over the bits of n/2, one sqrt if n is odd.
      int k = p.n_int >> 1;
      double base = s2, result = (p.n_int & 1) ? std::sqrt(s2) : 1.0;
      while (k) {
        if (k & 1) result *= base;
        base *= base;
        k >>= 1;
      }
      return result;
    }
    return std::pow(s2, 0.5 * p.n);
  }

  static bool evaluate(double r2, const Params& p, double& force_over_r, double& energy) {
    if (r2 >= p.rcut2) return false;
    evaluate_unshifted(r2, p, force_over_r, energy);
    energy -= p.shift;
    return true;
  }

 private:
  static void evaluate_unshifted(double r2, const Params& p, double& force_over_r,
                                 double& energy) {
    const double inv_r2 = 1.0 / r2;
    const double u = p.epsilon * power(p.sigma2 * inv_r2, p);
    energy = u;
    force_over_r = p.n * u * inv_r2;
  }
};

}  // namespace mesopart
