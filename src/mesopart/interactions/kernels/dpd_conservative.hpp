// Groot-Warren DPD soft repulsion, pair_style "dpd_conservative" (the conservative part of
// pair style "dpd"):  F(r) = a (1 - r/r_c) r_hat,  U(r) = (a r_c / 2) (1 - r/r_c)^2  for r < r_c.
// Finite at r = 0, so DPD beads may overlap; the dissipative and random terms are a separate
// Interaction (interactions/dpd_thermostat.hpp) so they can sit on top of any potential.
#pragma once
#include <cmath>

namespace mesopart {

struct DpdConservative {
  struct Params {
    double a = 0.0;  ///< maximum repulsion a_ij (force units), at r = 0
    double rcut = 1.0;
    double rcut2 = 1.0;
  };
  static constexpr const char* name = "dpd_conservative";

  static Params make(double a, double rcut) { return Params{a, rcut, rcut * rcut}; }

  static bool evaluate(double r2, const Params& p, double& force_over_r, double& energy) {
    if (r2 >= p.rcut2) return false;
    const double r = std::sqrt(r2);
    const double one_minus = 1.0 - r / p.rcut;
    energy = 0.5 * p.a * p.rcut * one_minus * one_minus;
    // At r = 0 the direction is undefined and the pair vector is zero anyway: no force
    // (and no 0 * inf = NaN).
    force_over_r = r2 > 0.0 ? p.a * one_minus / r : 0.0;
    return true;
  }
};

}  // namespace mesopart
