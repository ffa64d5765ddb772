// Continuum percolation of soft-core fibres against published thresholds, by the finite-size
// scaling sweep of fibres/percolation_threshold.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mesopart/core/random.hpp"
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

}  // namespace
}  // namespace mesopart
