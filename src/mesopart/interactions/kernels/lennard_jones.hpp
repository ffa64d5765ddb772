// Lennard-Jones, pair_style "lj":  U(r) = 4 eps [(sigma/r)^12 - (sigma/r)^6] - U(r_c),
//   F(r) = 24 eps [2 (sigma/r)^12 - (sigma/r)^6] / r  for r < r_c.
// WCA, pair_style "wca": the same law cut at r_c = 2^(1/6) sigma and shifted up by eps, so it
// is purely repulsive and goes smoothly to zero at r_c.
#pragma once
#include <cmath>

namespace mesopart {

struct LennardJones {
  struct Params {
    double epsilon = 0.0;
    double sigma2 = 1.0;
    double rcut = 0.0;
    double rcut2 = 0.0;
    double shift = 0.0;
  };
  static constexpr const char* name = "lj";

  static Params make(double epsilon, double sigma, double rcut, bool shift = true) {
    Params p{epsilon, sigma * sigma, rcut, rcut * rcut, 0.0};
    if (shift && rcut > 0) {
      const double s6 = std::pow(sigma / rcut, 6);
      p.shift = 4.0 * epsilon * (s6 * s6 - s6);
    }
    return p;
  }
  /// WCA: cut at the minimum 2^(1/6) sigma and shifted by +eps.
  static Params make_wca(double epsilon, double sigma) {
    return make(epsilon, sigma, std::pow(2.0, 1.0 / 6.0) * sigma, true);
  }

  static bool evaluate(double r2, const Params& p, double& force_over_r, double& energy) {
    if (r2 >= p.rcut2) return false;
    const double inv_r2 = 1.0 / r2;
    const double s2 = p.sigma2 * inv_r2;
    const double s6 = s2 * s2 * s2;
    energy = 4.0 * p.epsilon * (s6 * s6 - s6) - p.shift;
    force_over_r = 24.0 * p.epsilon * (2.0 * s6 * s6 - s6) * inv_r2;
    return true;
  }
};

/// WCA uses the Lennard-Jones law; a distinct type gives it its own registered name.
struct WeeksChandlerAndersen : LennardJones {
  static constexpr const char* name = "wca";
};

}  // namespace mesopart
