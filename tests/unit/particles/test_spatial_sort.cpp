#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/spatial_sort.hpp"

using namespace mesopart;

namespace {

ParticleData random_particles(std::size_t n, const Box& box) {
  ParticleData p;
  CounterRng rng(8, StreamId::lattice_jitter, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u{rng.uniform(), rng.uniform(), rng.uniform()};
    p.add(box.lo() + hadamard(u, box.lengths()), {}, 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  }
  return p;
}

double mean_consecutive_distance(const ParticleData& p, const Box& box) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.n_local(); ++i) s += norm(box.min_image(p.x[i] - p.x[i - 1]));
  return s / static_cast<double>(p.n_local() - 1);
}

}  // namespace

TEST(SpatialSort, IsAPermutationThatBringsNeighboursTogether) {
  const Box box({-5, 0, 0}, {25, 30, 30});
  ParticleData p = random_particles(20000, box);
  const auto order = spatial_sort_order(p, box, 1.5);
  ASSERT_EQ(order.size(), p.n_local());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);

  const double before = mean_consecutive_distance(p, box);
  p.permute_local(order);
  const double after = mean_consecutive_distance(p, box);
  // Random order: ~ the mean distance of two random points (~ 11 here). A cell-ordered
  // sequence mostly steps to the same or an adjacent cell of side 1.5.
  EXPECT_GT(before, 8.0);
  EXPECT_LT(after, 2.0);
}

TEST(SpatialSort, KeepsOldOrderInsideACellAndIsDeterministic) {
  const Box box = Box::cube(10.0);
  ParticleData p;
  // Interleave two far-apart clusters: a(0) b(1) a(2) b(3) ...
  for (int i = 0; i < 10; ++i)
    p.add(i % 2 == 0 ? Vec3{1.0 + 0.01 * i, 1, 1} : Vec3{8.0 - 0.01 * i, 8, 8}, {}, 1, 0.5, 0, i);
  const auto order = spatial_sort_order(p, box, 2.0);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 2, 4, 6, 8, 1, 3, 5, 7, 9}));
  EXPECT_EQ(spatial_sort_order(p, box, 2.0), order);
}

TEST(SpatialSort, WrapsPeriodicStraysAndRejectsBadCellSize) {
  const Box box = Box::cube(10.0);
  ParticleData p;
  p.add({9.5, 0.5, 0.5}, {}, 1, 0.5, 0, 0);
  p.add({0.5, 0.5, 0.5}, {}, 1, 0.5, 0, 1);
  p.add({-0.5, 0.5, 0.5}, {}, 1, 0.5, 0, 2);  // the image of x = 9.5: same cell as particle 0
  const auto order = spatial_sort_order(p, box, 1.0);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 0, 2}));
  EXPECT_THROW(spatial_sort_order(p, box, 0.0), Error);
  spatial_sort(p, box, 1.0);
  EXPECT_EQ(p.tag, (std::vector<std::int64_t>{1, 0, 2}));
}
