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

  /// b^K by repeated squaring, unrolled at compile time.
  template <int K>
  static constexpr double pow_k(double b) {
    if constexpr (K == 0) {
      return 1.0;
    } else if constexpr (K == 1) {
      return b;
    } else {
      const double h = pow_k<K / 2>(b);
      if constexpr (K % 2 == 0)
        return h * h;
      else
        return h * h * b;
    }
  }

  /// (sigma/r)^n from s2 = sigma^2 / r^2.
  static double power(double s2, const Params& p) {
    if (p.n_int > 0) {
      const int k = p.n_int >> 1;
      const double odd = (p.n_int & 1) ? std::sqrt(s2) : 1.0;
      // Larger exponents: square-and-multiply over the bits of n/2.
      double base = s2, result = odd;
      for (int bits = k; bits; bits >>= 1) {
        if (bits & 1) result *= base;
        base *= base;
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

  // Compile-time variants (see PairInteraction): when every species pair has the same
  // exponent from kVariants, the driver instantiates its loop with that exponent fixed, so
  // (sigma/r)^n becomes a handful of straight-line multiplies. Variant 0 is the general law.
  static constexpr int kVariants[] = {12, 24, 25, 50};
  static int variant(const Params* table, std::size_t count) {
    const int n = table[0].n_int;
    for (std::size_t k = 1; k < count; ++k)
      if (table[k].n_int != n) return 0;
    for (const int v : kVariants)
      if (v == n) return n;
    return 0;
  }
  template <int N>
  static bool evaluate_variant(double r2, const Params& p, double& force_over_r,
                               double& energy) {
    if constexpr (N == 0) {
      return evaluate(r2, p, force_over_r, energy);
    } else {
      if (r2 >= p.rcut2) return false;
      const double inv_r2 = 1.0 / r2;
      const double s2 = p.sigma2 * inv_r2;
      double u = pow_k<N / 2>(s2);
      if constexpr (N % 2 == 1) u *= std::sqrt(s2);
      u *= p.epsilon;
      energy = u - p.shift;
      force_over_r = N * u * inv_r2;
      return true;
    }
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
