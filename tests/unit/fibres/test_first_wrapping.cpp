#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <queue>
#include <vector>

#include "mesopart/core/random.hpp"
#include "mesopart/fibres/first_wrapping.hpp"
#include "mesopart/fibres/percolation_threshold.hpp"
#include "mesopart/fibres/segment_distance.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

namespace mesopart {
namespace {

/// Independent random fibres (uniform centres and axes) of one length and diameter.
FibreSet random_fibres(const Box& box, std::size_t n, double length, double diameter,
                       std::uint64_t seed) {
  FibreSet f;
  f.box = box;
  CounterRng rng(seed, StreamId::fibre_generation, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 c{box.lo().x + rng.uniform() * box.length(0),
                 box.lo().y + rng.uniform() * box.length(1),
                 box.lo().z + rng.uniform() * box.length(2)};
    const double z = 2 * rng.uniform() - 1, phi = 2 * M_PI * rng.uniform();
    const double s = std::sqrt(1 - z * z);
    f.add(c, {s * std::cos(phi), s * std::sin(phi), z}, length, diameter);
  }
  return f;
}

struct Bond { std::size_t to; Image shift; };

/// The bonds of all fibres by brute force over the 27 images.
std::vector<std::vector<Bond>> bonds_by_brute_force(const FibreSet& f, double delta) {
  const std::size_t n = f.size();
  std::vector<std::vector<Bond>> bonds(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
          for (int sz = -1; sz <= 1; ++sz) {
            const Image s{sx, sy, sz};
            bool allowed = true;
            for (int k = 0; k < 3; ++k) allowed = allowed && (f.box.periodic(k) || s[k] == 0);
            if (!allowed) continue;
            const Vec3 cj = f.centre[j] + Vec3{sx * f.box.length(0), sy * f.box.length(1),
                                               sz * f.box.length(2)};
            const SegmentClosest c = closest_points(f.centre[i], f.axis[i], f.half_segment(i), cj,
                                                    f.axis[j], f.half_segment(j));
            if (std::sqrt(c.distance2) - 0.5 * (f.diameter[i] + f.diameter[j]) <= delta) {
              bonds[i].push_back({j, s});
              bonds[j].push_back({i, {-sx, -sy, -sz}});
            }
          }
  return bonds;
}

/// Oracle: a BFS over the bonds among the first n fibres gives every fibre an image offset;
/// meeting a fibre again at another offset is a wrap.
std::array<bool, 3> wraps_by_bfs(const std::vector<std::vector<Bond>>& bonds, std::size_t n) {
  std::array<bool, 3> wraps{false, false, false};
  std::vector<int> seen(n, 0);
  std::vector<Image> offset(n);
  for (std::size_t start = 0; start < n; ++start) {
    if (seen[start]) continue;
    seen[start] = 1;
    offset[start] = {0, 0, 0};
    std::queue<std::size_t> q;
    q.push(start);
    while (!q.empty()) {
      const std::size_t a = q.front();
      q.pop();
      for (const Bond& b : bonds[a]) {
        if (b.to >= n) continue;
        Image o;
        for (int k = 0; k < 3; ++k) o[k] = offset[a][k] + b.shift[k];
        if (!seen[b.to]) {
          seen[b.to] = 1;
          offset[b.to] = o;
          q.push(b.to);
        } else {
          for (int k = 0; k < 3; ++k) wraps[k] = wraps[k] || o[k] != offset[b.to][k];
        }
      }
    }
  }
  return wraps;
}

TEST(FirstWrapping, AgreesWithABreadthFirstOracleOnEveryPrefix) {
  // Small boxes (1 or 2 cells along an axis) and a bounded axis included.
  struct Case { Box box; std::size_t n; double l, d, delta; };
  const std::vector<Case> cases{
      {Box::cube(3.2), 40, 3.0, 0.3, 0.0},
      {Box::cube(6.5), 200, 3.0, 0.3, 0.1},
      {Box({0, 0, 0}, {5, 5, 7}, {true, true, false}), 200, 2.0, 0.4, 0.05},
      {Box::cube(2.5), 60, 1.0, 1.0, 0.0},  // spheres
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Case& k = cases[c];
    const FibreSet f = random_fibres(k.box, k.n, k.l, k.d, 11 + c);
    const FirstWrapping w = first_wrapping(f, k.delta, false);
    const auto bonds = bonds_by_brute_force(f, k.delta);
    // Every case wraps somewhere, or it would test nothing.
    EXPECT_NE(w.any, FirstWrapping::never) << "case " << c;
    std::size_t ends = 0;
    for (const auto& b : bonds) ends += b.size();
    EXPECT_EQ(w.contacts, ends / 2) << "case " << c;
    for (int a = 0; a < 3; ++a) {
      // The oracle's first prefix that wraps along a.
      std::size_t first = FirstWrapping::never;
      for (std::size_t n = 1; n <= k.n && first == FirstWrapping::never; ++n)
        if (wraps_by_bfs(bonds, n)[a]) first = n;
      EXPECT_EQ(w.axis[a], first) << "case " << c << " axis " << a;
    }
  }
}

TEST(FirstWrapping, AChainOfTouchingSpheresWrapsWhenItCloses) {
  // 10 spheres of diameter 1 along x, 1 apart, in a periodic box of length 10: the loop closes
  // through the boundary with the 10th. Along y and z nothing wraps.
  FibreSet f;
  f.box = Box::cube(10.0);
  for (int k = 0; k < 10; ++k) f.add({0.5 + k, 5, 5}, {0, 0, 1}, 1.0, 1.0);
  const FirstWrapping w = first_wrapping(f, 1e-9, false);
  EXPECT_EQ(w.axis[0], 10u);
  EXPECT_EQ(w.axis[1], FirstWrapping::never);
  EXPECT_EQ(w.axis[2], FirstWrapping::never);
  EXPECT_EQ(w.any, 10u);
  EXPECT_EQ(w.contacts, 10u);
  // Cut once (a gap of 0.1 in the chain): no wrap, 9 contacts.
  f.centre[9].x += 0.05;
  f.centre[8].x -= 0.05;
  EXPECT_EQ(first_wrapping(f, 0.0, false).any, FirstWrapping::never);
  // A chain that reaches both faces of a bounded axis does not wrap.
  f.box = Box({0, 0, 0}, {10, 10, 10}, {false, true, true});
  f.centre[9].x -= 0.05;
  f.centre[8].x += 0.05;
  EXPECT_EQ(first_wrapping(f, 1e-9, false).any, FirstWrapping::never);
}

TEST(FirstWrapping, TwoFibresJoinedThroughTwoImagesWrap) {
  // Box 4.2 along x, fibres of length 4 along x: b's two images both touch a.
  FibreSet f;
  f.box = Box({0, 0, 0}, {4.2, 10, 10});
  f.add({1.0, 5, 5}, {1, 0, 0}, 4.0, 0.5);
  f.add({3.1, 5.4, 5}, {1, 0, 0}, 4.0, 0.5);
  const FirstWrapping w = first_wrapping(f, 0.0, false);
  EXPECT_EQ(w.contacts, 2u);
  EXPECT_EQ(w.axis[0], 2u);
  EXPECT_EQ(w.axis[1], FirstWrapping::never);
}

TEST(PercolationThreshold, StraightLineExtrapolation) {
  // eta_half = 0.3 + 0.5 L^(-1/nu) exactly: the intercept comes back, chi2 = 0.
  const double nu = 0.8765;
  std::vector<double> l{4, 6, 9, 13}, e, s{0.01, 0.01, 0.02, 0.02};
  for (const double x : l) e.push_back(0.3 + 0.5 * std::pow(x, -1 / nu));
  const ThresholdFit fit = extrapolate_threshold(l, e, s, nu);
  EXPECT_NEAR(fit.eta_c, 0.3, 1e-12);
  EXPECT_NEAR(fit.slope, 0.5, 1e-12);
  EXPECT_NEAR(fit.chi2, 0.0, 1e-20);
  EXPECT_EQ(fit.ndf, 2);
  EXPECT_GT(fit.error, 0.0);
  EXPECT_THROW(extrapolate_threshold({4}, {0.3}, {0.01}, nu), std::runtime_error);
  EXPECT_THROW(extrapolate_threshold({4, 4}, {0.3, 0.3}, {0.01, 0.01}, nu), std::runtime_error);
}

TEST(PercolationThreshold, SweepIsTheSameForAnyThreadCount) {
  const auto source = [](double box, std::size_t n, std::uint64_t r) {
    return random_fibres(Box::cube(box), n, 1.0, 1.0, 1000 + r);
  };
  PercolationSweepSettings s;
  s.box_lengths = {4.0, 6.0};
  s.realisations = 24;
  s.mean_volume = M_PI / 6;
  s.eta_max = 0.8;
  const PercolationSweep a = sweep_percolation(source, s);
  ASSERT_EQ(a.boxes.size(), 2u);
  EXPECT_EQ(a.boxes[0].eta_star.size(), 72u);  // 3 axes pooled
  EXPECT_EQ(a.boxes[0].censored, 0u);
  EXPECT_GT(a.boxes[0].eta_half, 0.1);
  EXPECT_LT(a.boxes[0].eta_half, 0.6);
  EXPECT_EQ(a.boxes[0].curve_r.back(), 1.0);
  EXPECT_EQ(a.boxes[0].curve_r.front(), 0.0);
#ifdef MESOPART_HAVE_OPENMP
  omp_set_num_threads(2);
  const PercolationSweep b = sweep_percolation(source, s);
  omp_set_num_threads(1);
  EXPECT_EQ(a.boxes[1].eta_star, b.boxes[1].eta_star);
  EXPECT_EQ(a.fit.eta_c, b.fit.eta_c);
#endif
  s.eta_max = 0.05;  // nothing wraps: refused
  EXPECT_THROW(sweep_percolation(source, s), std::runtime_error);
}

}  // namespace
}  // namespace mesopart
