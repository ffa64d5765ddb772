// Continuum percolation of soft-core fibres against published thresholds, by the finite-size
// scaling sweep of fibres/percolation_threshold.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesopart/core/random.hpp"
#include "mesopart/fibres/excluded_volume.hpp"
#include "mesopart/fibres/fibre_generation.hpp"
#include "mesopart/fibres/percolation_threshold.hpp"

namespace mesopart {
namespace {

/// Overlapping spheres of diameter 1 (fibres with L = D), uniform in a periodic cube.
FibreSet spheres(double box, std::size_t n, std::uint64_t realisation) {
  FibreSet f;
  f.box = Box::cube(box);
  CounterRng rng(2026, StreamId::fibre_generation, realisation);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 c{rng.uniform() * box, rng.uniform() * box, rng.uniform() * box};
    f.add(c, {0, 0, 1}, 1.0, 1.0);
  }
  return f;
}

TEST(FibrePercolation, OverlappingSpheresPercolateAtLorenzZiffsEta) {
  // Lorenz & Ziff, J. Chem. Phys. 114, 3659 (2001): eta_c = 0.341889(3) for overlapping spheres
  // (eta = n (pi/6) D^3 with bonds where centres are closer than D). The check: within 1%.
  PercolationSweepSettings s;
  s.box_lengths = {6.0, 9.0, 13.0, 19.0};
  s.realisations = 400;
  s.mean_volume = M_PI / 6.0;
  s.eta_max = 0.6;
  s.delta = 0.0;
  const PercolationSweep sweep = sweep_percolation(spheres, s);
  for (const BoxThreshold& b : sweep.boxes)
    std::printf("L = %4.1f D: eta_half = %.5f +- %.5f, mean %.5f +- %.5f, width %.4f\n",
                b.box_length, b.eta_half, b.eta_half_error, b.eta_mean, b.eta_mean_error,
                b.width);
  std::printf("eta_c = %.5f +- %.5f (slope %.4f, chi2 %.2f / %d)\n", sweep.fit.eta_c,
              sweep.fit.error, sweep.fit.slope, sweep.fit.chi2, sweep.fit.ndf);
  EXPECT_NEAR(sweep.fit.eta_c, 0.341889, 0.01 * 0.341889);
  // The error bar is honest: the reference within 3 sigma, and the bar itself below 1%.
  EXPECT_LT(std::abs(sweep.fit.eta_c - 0.341889), 3 * sweep.fit.error + 1e-4);
  EXPECT_LT(sweep.fit.error, 0.01 * 0.341889);
}

/// eta_c of soft-core rods of aspect ratio `aspect` with axes from `orientations`, wrapping along
/// `criterion`, boxes of 2, 3 and 4 L, 150 realisations each.
ThresholdFit rod_threshold(double aspect, const OrientationDistribution& orientations,
                           WrapCriterion criterion, double* second_virial) {
  FibreRecipe recipe;
  recipe.diameter = 1.0;
  recipe.lengths = LengthDistribution::fixed(aspect);
  recipe.orientations = orientations;
  *second_virial = recipe.lengths.mean_volume(1.0) / mean_excluded_volume(recipe, 0.0);
  PercolationSweepSettings s;
  s.box_lengths = {2 * aspect, 3 * aspect, 4 * aspect};
  s.realisations = 150;
  s.mean_volume = recipe.lengths.mean_volume(1.0);
  s.eta_max = 6 * *second_virial;
  s.criterion = criterion;
  const auto source = [&](double box, std::size_t n, std::uint64_t r) {
    return soft_core_fibres(Box::cube(box), recipe, FibreAmount::of_count(n), 11, r);
  };
  return sweep_percolation(source, s).fit;
}

TEST(FibrePercolation, ThresholdFallsWithAspectRatioAndRisesWithAlignment) {
  // The checks: longer rods percolate at lower eta, aligned rods at higher; and the
  // mean number of contacts per fibre at the threshold, rho_c <V_ex> = eta_c / eta_SV, lies
  // between the slender-rod limit 1 and the spheres' 2.73 (Balberg's 1.4 - 2.8).
  double sv5 = 0, sv10 = 0, sv10_ordered = 0;
  const ThresholdFit r5 =
      rod_threshold(5, OrientationDistribution::isotropic(), WrapCriterion::axes, &sv5);
  const ThresholdFit r10 =
      rod_threshold(10, OrientationDistribution::isotropic(), WrapCriterion::axes, &sv10);
  const ThresholdFit ordered = rod_threshold(10, OrientationDistribution::maier_saupe(0.8),
                                             WrapCriterion::axes, &sv10_ordered);
  std::printf("L/D = 5: eta_c = %.5f +- %.5f (SV %.5f); L/D = 10: %.5f +- %.5f (SV %.5f); "
              "L/D = 10, S2 = 0.8: %.5f +- %.5f (SV %.5f)\n",
              r5.eta_c, r5.error, sv5, r10.eta_c, r10.error, sv10, ordered.eta_c, ordered.error,
              sv10_ordered);
  EXPECT_GT(r5.eta_c - r10.eta_c, 3 * std::hypot(r5.error, r10.error));
  EXPECT_GT(ordered.eta_c - r10.eta_c, 3 * std::hypot(ordered.error, r10.error));
  for (const double contacts : {r5.eta_c / sv5, r10.eta_c / sv10}) {
    EXPECT_GT(contacts, 1.0);
    EXPECT_LT(contacts, 2.8);
  }
  // Alignment raises the second-virial estimate too (fewer crossings: <|sin gamma|> falls).
  EXPECT_GT(sv10_ordered, sv10);
}

}  // namespace
}  // namespace mesopart
