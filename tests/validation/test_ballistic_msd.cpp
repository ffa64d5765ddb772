// Ballistic mean-squared displacement of an ideal gas run through the engine: every particle
// flies straight, so MSD(t) = <v^2> t^2 exactly. The box is small (L = 3) and the run long, so
// particles cross the periodic faces many times: the unwrapped positions x + image * L must
// carry every crossing, or the MSD falls far below <v^2> t^2.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "validation_util.hpp"

using namespace mesopart;
using namespace mesopart::validation;

namespace {

void add_unwrapped_frame(MsdAccumulator& msd, const Simulation& sim) {
  const ParticleData& p = sim.system().particles;
  const Box& box = sim.system().box;
  std::vector<Vec3> unwrapped(p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i) unwrapped[i] = box.unwrap(p.x[i], p.image[i]);
  msd.add_frame(sim.system().time, std::span(p.tag.data(), p.n_local()), unwrapped);
}

TEST(BallisticMsd, IdealGasMsdIsMeanSquareSpeedTimesTimeSquared) {
  const double length = 3.0, dt = 0.005;
  auto sim = make_free_sim(ideal_gas(400, length, 1.0, 31), dt);
  sim->setup();
  const ParticleData& p = sim->system().particles;
  double mean_v2 = 0.0;
  for (std::size_t i = 0; i < p.n_local(); ++i) mean_v2 += norm2(p.v[i]);
  mean_v2 /= static_cast<double>(p.n_local());

  MsdAccumulator msd(MsdOrigins::single, /*remove_drift=*/false);
  add_unwrapped_frame(msd, *sim);
  for (int frame = 0; frame < 20; ++frame) {
    sim->run(200, false);
    add_unwrapped_frame(msd, *sim);
  }
  // t = 20: the rms particle crosses the box ~ 20 * sqrt(3) / 3 = 11.5 times per run.
  int max_crossings = 0;
  long total_crossings = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (int d = 0; d < 3; ++d) {
      max_crossings = std::max(max_crossings, std::abs(p.image[i][d]));
      total_crossings += std::abs(p.image[i][d]);
    }
  EXPECT_GT(max_crossings, 10);
  EXPECT_GT(total_crossings, 400L * 3 * 5);
  // Positions are wrapped at list builds only, so they stray at most skin/2 out of the box.
  const double slack = 0.5 * sim->neighbor_list().skin();
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (int d = 0; d < 3; ++d) {
      ASSERT_GE(p.x[i][d], -slack);
      ASSERT_LT(p.x[i][d], length + slack);
    }

  // The only error is the round-off of x += v dt (~1e-16 L per step): 1e-9 is generous.
  const auto points = msd.results();
  ASSERT_EQ(points.size(), 21u);
  double worst = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const double expected = mean_v2 * points[k].lag * points[k].lag;
    worst = std::max(worst, std::abs(points[k].msd / expected - 1.0));
    EXPECT_NEAR(points[k].msd, expected, 1e-9 * expected) << "lag " << points[k].lag;
  }
  EXPECT_NEAR(points.back().lag, 20.0, 1e-9);
  fmt::print("largest |MSD / (<v^2> t^2) - 1| = {:.2e}; max crossings {} (total {})\n", worst,
             max_crossings, total_crossings);
}

}  // namespace
