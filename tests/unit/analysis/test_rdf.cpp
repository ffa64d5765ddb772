#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mesopart/analysis/rdf.hpp"
#include "mesopart/core/box.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"

using namespace mesopart;

namespace {

std::vector<Vec3> uniform_points(const Box& box, std::size_t n, std::uint64_t frame) {
  CounterRng rng(2024, StreamId::random_insertion, frame);
  std::vector<Vec3> x(n);
  for (auto& p : x)
    for (int d = 0; d < 3; ++d) p[d] = box.lo()[d] + box.length(d) * rng.uniform();
  return x;
}

std::vector<int> random_species(std::size_t n, double fraction_b, std::uint64_t frame) {
  CounterRng rng(99, StreamId::random_insertion, frame, 1);
  std::vector<int> s(n);
  for (auto& t : s) t = rng.uniform() < fraction_b ? 1 : 0;
  return s;
}

double shell(double lo, double hi) {
  return 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo);
}

}  // namespace

// Uniform random points: g = 1 in every bin within the Poisson noise of its pair count. The box
// alternates between two volumes, so a normalisation that ignored the per-frame volume fails.
TEST(Rdf, IdealGasIsOneWithinPoissonNoise) {
  const std::size_t n = 4000;
  const int bins = 20, frames = 6;
  const double r_max = 5.0;
  RdfAccumulator rdf(r_max, bins, 1);
  double ideal_pair_density = 0.0;
  for (int f = 0; f < frames; ++f) {
    const Box box = Box::cube(f % 2 == 0 ? 20.0 : 24.0);
    const auto x = uniform_points(box, n, f);
    const std::vector<int> species(n, 0);
    rdf.add_frame(box, x, species);
    ideal_pair_density += 0.5 * n * (n - 1.0) / box.volume();
  }
  EXPECT_EQ(rdf.frames(), static_cast<std::uint64_t>(frames));
  const auto g = rdf.g_total();
  const auto g00 = rdf.g(0, 0);
  const auto counts = rdf.pair_counts(0, 0);
  const double dr = r_max / bins;
  double chi2 = 0.0;
  for (int k = 0; k < bins; ++k) {
    const double expected = ideal_pair_density * shell(k * dr, (k + 1) * dr);
    const double sigma = 1.0 / std::sqrt(expected);  // relative Poisson error of the bin
    EXPECT_NEAR(g[k], 1.0, 4.5 * sigma) << "bin " << k << " expected count " << expected;
    EXPECT_DOUBLE_EQ(g[k], g00[k]);
    EXPECT_DOUBLE_EQ(g[k], counts[k] / expected);
    chi2 += (counts[k] - expected) * (counts[k] - expected) / expected;
  }
  // Every bin fluctuates like Poisson noise (chi2 ~ bins), no systematic tilt.
  EXPECT_LT(chi2, bins + 5.0 * std::sqrt(2.0 * bins));
  const auto r = rdf.r();
  EXPECT_DOUBLE_EQ(r[0], 0.5 * dr);
  EXPECT_DOUBLE_EQ(r[bins - 1], r_max - 0.5 * dr);
}

// Two species, ideal: every g_ab ~ 1, and the coordination numbers are consistent.
TEST(Rdf, SpeciesResolvedIdealGasIsOne) {
  const std::size_t n = 4000;
  const int bins = 10, frames = 4;
  const double r_max = 4.0, length = 18.0;
  RdfAccumulator rdf(r_max, bins, 2, {"A", "B"});
  const Box box = Box::cube(length);
  double n_a = 0, n_b = 0;
  std::vector<double> ideal(3, 0.0);  // AA, AB, BB pair densities summed over frames
  for (int f = 0; f < frames; ++f) {
    const auto x = uniform_points(box, n, 100 + f);
    const auto s = random_species(n, 0.25, f);
    const double b = static_cast<double>(std::count(s.begin(), s.end(), 1));
    const double a = static_cast<double>(n) - b;
    n_a += a;
    n_b += b;
    ideal[0] += 0.5 * a * (a - 1) / box.volume();
    ideal[1] += a * b / box.volume();
    ideal[2] += 0.5 * b * (b - 1) / box.volume();
    rdf.add_frame(box, x, s);
  }
  const double dr = r_max / bins;
  const int pairs[3][2] = {{0, 0}, {0, 1}, {1, 1}};
  for (int p = 0; p < 3; ++p) {
    const auto g = rdf.g(pairs[p][0], pairs[p][1]);
    const auto g_swapped = rdf.g(pairs[p][1], pairs[p][0]);
    for (int k = 0; k < bins; ++k) {
      const double sigma = 1.0 / std::sqrt(ideal[p] * shell(k * dr, (k + 1) * dr));
      EXPECT_NEAR(g[k], 1.0, 4.5 * sigma) << "pair " << p << " bin " << k;
      EXPECT_EQ(g[k], g_swapped[k]);
    }
  }
  // Each A-B pair is one B around an A and one A around a B.
  const auto n_ab = rdf.coordination(0, 1), n_ba = rdf.coordination(1, 0);
  EXPECT_NEAR(n_ab.back() * n_a, n_ba.back() * n_b, 1e-6 * n_ab.back() * n_a);
  // Ideal: n_AB(r_max) = rho_B * (4 pi / 3) r_max^3 within the noise.
  const double expected_ab = n_b / frames / box.volume() * shell(0, r_max);
  EXPECT_NEAR(n_ab.back(), expected_ab, 4.5 * expected_ab / std::sqrt(ideal[1] * shell(0, r_max)));
  // The totals add up: all neighbours = A neighbours + B neighbours, averaged over centres.
  const auto n_aa = rdf.coordination(0, 0), n_bb = rdf.coordination(1, 1),
             n_total = rdf.coordination_total();
  EXPECT_NEAR(n_total.back(),
              (n_a * (n_aa.back() + n_ab.back()) + n_b * (n_ba.back() + n_bb.back())) / (n_a + n_b),
              1e-9);
}

// Simple cubic lattice, two interpenetrating species on alternating sites (rock salt):
// first peak at the lattice constant, 6 first neighbours (all of the other species), then
// 12 second and 8 third neighbours.
TEST(Rdf, SimpleCubicLatticePeakAndCoordination) {
  const int cells = 10;
  const double a = 1.0;
  const Box box = Box::cube(cells * a);
  std::vector<Vec3> x;
  std::vector<int> s;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k) {
        x.push_back({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a});
        s.push_back((i + j + k) % 2);
      }
  // 237 bins: no lattice distance lies on a bin edge.
  const int bins = 237;
  const double r_max = 2.5;
  RdfAccumulator rdf(r_max, bins, 2, {"Na", "Cl"});
  rdf.add_frame(box, x, s);
  const auto g = rdf.g_total();
  const double dr = r_max / bins;
  const auto peak = std::max_element(g.begin(), g.end()) - g.begin();
  EXPECT_EQ(peak, static_cast<long>(a / dr));
  EXPECT_NEAR(rdf.r()[peak], a, dr);
  auto bin_of = [&](double r) { return static_cast<std::size_t>(r / dr); };
  const auto n = rdf.coordination_total();
  EXPECT_DOUBLE_EQ(n[bin_of(0.9)], 0.0);
  EXPECT_DOUBLE_EQ(n[bin_of(1.2)], 6.0);
  EXPECT_DOUBLE_EQ(n[bin_of(1.6)], 18.0);
  EXPECT_DOUBLE_EQ(n[bin_of(1.9)], 26.0);
  EXPECT_DOUBLE_EQ(n[bin_of(2.1)], 32.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(0, 1)[bin_of(1.2)], 6.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(1, 0)[bin_of(1.2)], 6.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(0, 0)[bin_of(1.2)], 0.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(0, 0)[bin_of(1.6)], 12.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(1, 1)[bin_of(1.9)], 12.0);
  EXPECT_DOUBLE_EQ(rdf.coordination(0, 1)[bin_of(1.9)], 6.0 + 8.0);
  // The first shell is one bin holding 6 neighbours per particle: g = 6 / (rho' * shell),
  // with rho' = (N - 1) / V, the density of the others seen from one particle.
  const double rho = (x.size() - 1.0) / box.volume();
  EXPECT_NEAR(g[peak], 6.0 / (rho * shell(peak * dr, (peak + 1) * dr)), 1e-9);
}

// The cell search against an O(N^2) minimum-image loop, in boxes with 1, 2, 3 and more cells
// along an axis, a bounded axis, and positions outside the box on periodic axes.
TEST(Rdf, PairCountsMatchBruteForce) {
  struct Case {
    Box box;
    double r_max;
  };
  const std::vector<Case> cases{
      {Box({0, 0, 0}, {2.0, 3.1, 1.2}, {true, true, false}), 1.0},
      {Box({-3, -1, 2}, {4.0, 6.5, 9.0}, {true, false, true}), 1.6},
      {Box({0, 0, 0}, {5.0, 5.0, 5.0}, {false, false, false}), 2.9},
  };
  const int bins = 17;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Box& box = cases[c].box;
    const double r_max = cases[c].r_max;
    const std::size_t n = 400;
    auto x = uniform_points(box, n, 500 + c);
    // Shift some points by whole periods: the result must not change.
    for (std::size_t i = 0; i < n; i += 3)
      for (int d = 0; d < 3; ++d)
        if (box.periodic(d)) x[i][d] += (static_cast<int>(i % 5) - 2) * box.length(d);
    const auto s = random_species(n, 0.5, c);
    RdfAccumulator rdf(r_max, bins, 2);
    rdf.add_frame(box, x, s);

    std::vector<std::vector<std::uint64_t>> brute(3, std::vector<std::uint64_t>(bins, 0));
    std::vector<Vec3> folded = x;
    for (auto& p : folded) {
      Image img{0, 0, 0};
      box.wrap(p, img);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double r = norm(box.min_image(folded[j] - folded[i]));
        if (r >= r_max) continue;
        brute[s[i] + s[j]][std::min(static_cast<int>(r / (r_max / bins)), bins - 1)] += 1;
      }
    EXPECT_EQ(rdf.pair_counts(0, 0), brute[0]) << "case " << c;
    EXPECT_EQ(rdf.pair_counts(0, 1), brute[1]) << "case " << c;
    EXPECT_EQ(rdf.pair_counts(1, 0), brute[1]) << "case " << c;
    EXPECT_EQ(rdf.pair_counts(1, 1), brute[2]) << "case " << c;
  }
}

// Strays beyond a bounded wall are binned into the edge cells, not dropped: pairs of them, and
// pairs with particles just inside, are all found. Some sit so far out (1e12 cell widths, and
// +-1e300) that the cell coordinate does not fit an int; they must pair with nothing and must
// not index outside the grid (a sanitizer build flags the float-to-int overflow).
TEST(Rdf, StraysBeyondABoundedWallPairLikeTheBruteForce) {
  const Box box({0, 0, 0}, {6.0, 6.0, 6.0}, {true, true, false});
  const double r_max = 1.5;
  const int bins = 9;
  const std::size_t n_inside = 300;
  auto x = uniform_points(box, n_inside, 900);
  CounterRng rng(7, StreamId::random_insertion, 901);
  // A cloud just below the wall z = 0 and one far above z = 6, each dense enough to pair.
  for (int k = 0; k < 40; ++k)
    x.push_back({6.0 * rng.uniform(), 6.0 * rng.uniform(), -3.0 * rng.uniform()});
  for (int k = 0; k < 40; ++k)
    x.push_back({6.0 * rng.uniform(), 6.0 * rng.uniform(), 500.0 + 1.5 * rng.uniform()});
  x.push_back({1.0, 1.0, 1.0e12});
  x.push_back({1.0, 1.0, 1.0e12 + 0.5});  // a pair at r = 0.5, far past the int range
  x.push_back({2.0, 2.0, 1.0e300});
  x.push_back({2.0, 2.0, -1.0e300});
  const std::size_t n = x.size();
  const std::vector<int> s(n, 0);
  RdfAccumulator rdf(r_max, bins, 1);
  rdf.add_frame(box, x, s);

  std::vector<std::uint64_t> brute(bins, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double r = norm(box.min_image(x[j] - x[i]));
      if (r >= r_max) continue;
      brute[std::min(static_cast<int>(r / (r_max / bins)), bins - 1)] += 1;
    }
  EXPECT_EQ(rdf.pair_counts(0, 0), brute);
  // The 1e12 pair lands in bin 3 (0.5 / (1.5 / 9) = 3); the brute force must see it too.
  EXPECT_GE(brute[3], 1u);
  std::uint64_t total = 0;
  for (auto c : brute) total += c;
  EXPECT_GT(total, 100u);  // the clouds outside really do pair
}

TEST(Rdf, RejectsRMaxBeyondHalfTheShortestPeriodicLength) {
  const Box box({0, 0, 0}, {12.0, 10.0, 3.0}, {true, true, false});
  const std::vector<Vec3> x{{1, 1, 1}, {2, 2, 2}};
  const std::vector<int> s{0, 0};
  RdfAccumulator ok(5.0, 10, 1);  // the bounded z axis sets no limit
  EXPECT_NO_THROW(ok.add_frame(box, x, s));
  RdfAccumulator too_long(5.01, 10, 1);
  try {
    too_long.add_frame(box, x, s);
    FAIL() << "r_max 5.01 in a box with a periodic length 10 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("largest allowed is 5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(too_long.frames(), 0u);
  EXPECT_THROW(RdfAccumulator(0.0, 10, 1), Error);
  EXPECT_THROW(RdfAccumulator(1.0, 0, 1), Error);
  EXPECT_THROW(RdfAccumulator(1.0, 10, 2, {"A"}), Error);
  EXPECT_THROW(RdfAccumulator(1.0, 10, 2, {"A", "A"}), Error);
  RdfAccumulator two(1.0, 10, 2);
  const std::vector<int> bad_species{0, 2};
  EXPECT_THROW(two.add_frame(box, x, bad_species), Error);
  const std::vector<int> short_species{0};
  EXPECT_THROW(two.add_frame(box, x, short_species), Error);
  const std::vector<Vec3> not_finite{{1, 1, 1}, {std::nan(""), 2, 2}};
  EXPECT_THROW(two.add_frame(box, not_finite, s), Error);
  EXPECT_EQ(two.frames(), 0u);
}

TEST(Rdf, CsvColumns) {
  RdfAccumulator rdf(2.0, 4, 2, {"A", "B"});
  const Box box = Box::cube(6.0);
  const auto x = uniform_points(box, 50, 7);
  rdf.add_frame(box, x, random_species(50, 0.5, 7));
  std::ostringstream out;
  rdf.write_csv(out);
  const std::string text = out.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "r,g_total,g_A_A,g_A_B,g_B_B,n_total,n_A_A,n_A_B,n_B_A,n_B_B");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
  EXPECT_EQ(text.substr(text.find('\n') + 1, 5), "0.25,");
}

// Save after 3 frames, restore into a fresh accumulator, add 2 more: the same numbers as 5
// frames without a break.
TEST(Rdf, SaveLoadContinuesExactly) {
  const Box box = Box::cube(9.0);
  const std::size_t n = 600;
  RdfAccumulator uninterrupted(3.0, 30, 2, {"A", "B"}), first(3.0, 30, 2, {"A", "B"});
  for (int f = 0; f < 5; ++f) {
    const auto x = uniform_points(box, n, 300 + f);
    const auto s = random_species(n, 0.4, 300 + f);
    uninterrupted.add_frame(box, x, s);
    if (f < 3) first.add_frame(box, x, s);
  }
  ByteWriter writer;
  first.save_state(writer);
  RdfAccumulator resumed(3.0, 30, 2, {"A", "B"});
  ByteReader reader(writer.bytes());
  resumed.load_state(reader);
  EXPECT_TRUE(reader.at_end());
  EXPECT_EQ(resumed.frames(), 3u);
  for (int f = 3; f < 5; ++f)
    resumed.add_frame(box, uniform_points(box, n, 300 + f), random_species(n, 0.4, 300 + f));
  EXPECT_EQ(resumed.frames(), 5u);
  EXPECT_EQ(resumed.g_total(), uninterrupted.g_total());
  EXPECT_EQ(resumed.g(0, 1), uninterrupted.g(0, 1));
  EXPECT_EQ(resumed.coordination(1, 1), uninterrupted.coordination(1, 1));
  std::ostringstream a, b;
  resumed.write_csv(a);
  uninterrupted.write_csv(b);
  EXPECT_EQ(a.str(), b.str());

  // A state for other settings is refused.
  RdfAccumulator other_bins(3.0, 31, 2, {"A", "B"}), other_names(3.0, 30, 2, {"A", "C"});
  ByteReader r1(writer.bytes()), r2(writer.bytes());
  EXPECT_THROW(other_bins.load_state(r1), Error);
  EXPECT_THROW(other_names.load_state(r2), Error);
}
