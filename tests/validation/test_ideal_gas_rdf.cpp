// g(r) of a live ideal gas: uniform random points moved by free flight between frames. For
// independent uniform points on a torus the pair count in a shell is binomial (two pairs that
// share a particle are uncorrelated), so each bin of g has the Poisson error 1/sqrt(expected
// pairs), and g must be 1 within that error in every bin, with chi^2 per bin ~ 1.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "mesopart/analysis/rdf.hpp"
#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

TEST(IdealGasRdf, IsOneWithinPoissonNoiseInEveryBin) {
  const std::size_t n = 1000;
  const double length = 10.0, r_max = 4.5;
  const int bins = 45, frames = 40;
  auto sim = make_free_sim(ideal_gas(n, length, 1.0, 41), 0.01);
  RdfAccumulator rdf(r_max, bins, 1);
  for (int f = 0; f < frames; ++f) {
    // t = 5 between frames: pair separations move by ~ sqrt(2) * 5 per axis against a box of
    // 10, so successive frames are practically independent (overlap factor ~ e^-10).
    sim->run(500, false);
    const ParticleData& p = sim->system().particles;
    rdf.add_frame(sim->system().box, std::span(p.x.data(), p.n_local()),
                  std::span(p.species.data(), p.n_local()));
  }
  const auto g = rdf.g_total();
  const auto counts = rdf.pair_counts(0, 0);
  const double pairs_per_volume = 0.5 * n * (n - 1) / (length * length * length);
  const double width = r_max / bins;
  double chi2 = 0.0;
  for (int b = 0; b < bins; ++b) {
    const double lo = b * width, hi = lo + width;
    const double expected =
        frames * pairs_per_volume * (4.0 * M_PI / 3.0) * (hi * hi * hi - lo * lo * lo);
    const double sigma = 1.0 / std::sqrt(expected);  // 0.11 in bin 0, 0.0014 at r_max
    EXPECT_NEAR(g[b], 1.0, 4.0 * sigma) << "bin " << b << " (" << counts[b] << " pairs)";
    chi2 += std::pow((g[b] - 1.0) / sigma, 2);
  }
  fmt::print("chi^2 = {:.1f} over {} bins\n", chi2, bins);
  // chi^2 over 45 bins: mean 45, standard deviation sqrt(90) = 9.5; accept 4 of them. Seed 41
  // gives 61.5 (+1.7 sd); seeds 1-8 gave 37-52, so the Poisson errors are right.
  EXPECT_GT(chi2, bins - 4.0 * std::sqrt(2.0 * bins));
  EXPECT_LT(chi2, bins + 4.0 * std::sqrt(2.0 * bins));
}

}  // namespace
