#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/fibres/fibre_generation.hpp"
#include "mesopart/fibres/fibre_set.hpp"
#include "mesopart/fibres/segment_distance.hpp"

using namespace mesopart;

namespace {

constexpr double kPi = std::numbers::pi;
double p2(double c) {
  return 1.5 * c * c - 0.5;
}

/// The smallest surface gap in the set, by brute force: every pair (and every fibre with its
/// own images) through all 27 periodic images, only the zero shift along bounded axes. With
/// centres in the box and the box longer than any fibre, images -1, 0, +1 hold every contact.
/// Pairs whose centres are farther apart than h_i + h_j + (D_i + D_j) / 2 cannot touch and are
/// skipped (+inf when no pair is that close).
double smallest_gap_oracle(const FibreSet& f) {
  double best = std::numeric_limits<double>::infinity();
  std::array<std::vector<int>, 3> shifts;
  for (int d = 0; d < 3; ++d)
    shifts[d] = f.box.periodic(d) ? std::vector<int>{-1, 0, 1} : std::vector<int>{0};
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t j = i; j < f.size(); ++j)
      for (const int sx : shifts[0])
        for (const int sy : shifts[1])
          for (const int sz : shifts[2]) {
            if (i == j && sx == 0 && sy == 0 && sz == 0) continue;
            const Vec3 shift{sx * f.box.length(0), sy * f.box.length(1), sz * f.box.length(2)};
            const double reach =
                f.half_segment(i) + f.half_segment(j) + 0.5 * (f.diameter[i] + f.diameter[j]);
            if (norm2(f.centre[i] - f.centre[j] - shift) > reach * reach) continue;
            const SegmentClosest c =
                closest_points(f.centre[i], f.axis[i], f.half_segment(i), f.centre[j] + shift,
                               f.axis[j], f.half_segment(j));
            best = std::min(best, std::sqrt(c.distance2) - 0.5 * (f.diameter[i] + f.diameter[j]));
          }
  return best;
}

void expect_inside(const FibreSet& f) {
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      if (f.box.periodic(d)) {
        EXPECT_GE(f.centre[i][d], f.box.lo()[d]);
        EXPECT_LT(f.centre[i][d], f.box.hi()[d]);
      } else {  // the whole fibre between the walls
        const double extent = f.half_segment(i) * std::abs(f.axis[i][d]) + 0.5 * f.diameter[i];
        EXPECT_GE(f.centre[i][d] - extent, f.box.lo()[d] - 1e-12) << "fibre " << i;
        EXPECT_LE(f.centre[i][d] + extent, f.box.hi()[d] + 1e-12) << "fibre " << i;
      }
    }
}

/// Runs f, expects an Error whose text contains every one of `words`.
void expect_error(const std::function<void()>& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown (expected one mentioning " << words.front() << ")";
  } catch (const Error& e) {
    const std::string text = e.what();
    for (const std::string& w : words)
      EXPECT_NE(text.find(w), std::string::npos) << "'" << w << "' not in: " << text;
  }
}

/// Kolmogorov-Smirnov distance of a sample from a CDF.
double ks_distance(std::vector<double> x, const std::function<double(double)>& cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, std::abs(f - i / n), std::abs((i + 1) / n - f)});
  }
  return d;
}
/// The KS distance a correct sampler exceeds with probability 1e-4 (asymptotic Kolmogorov
/// distribution: P(sqrt(n) D > c) ~ 2 exp(-2 c^2)).
double ks_limit(std::size_t n) {
  return std::sqrt(-0.5 * std::log(0.5e-4)) / std::sqrt(static_cast<double>(n));
}

struct Moments {
  double mean = 0.0, sd = 0.0, m4 = 0.0;  ///< m4: fourth central moment
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (const double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  double m2 = 0.0;
  for (const double v : x) {
    const double d = (v - m.mean) * (v - m.mean);
    m2 += d;
    m.m4 += d * d;
  }
  m2 /= static_cast<double>(x.size());
  m.m4 /= static_cast<double>(x.size());
  m.sd = std::sqrt(m2);
  return m;
}
/// 5 standard errors of the sample mean and of the sample sd (delta method on the variance).
double mean_tolerance(const Moments& m, std::size_t n) {
  return 5.0 * m.sd / std::sqrt(1.0 * n);
}
double sd_tolerance(const Moments& m, std::size_t n) {
  return 5.0 * std::sqrt((m.m4 - std::pow(m.sd, 4)) / n) / (2.0 * m.sd);
}

std::vector<Vec3> sample_axes(const OrientationDistribution& o, std::size_t n, std::uint64_t seed) {
  std::vector<Vec3> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    CounterRng rng(seed, StreamId::fibre_generation, 0, k, 1);
    out.push_back(o.sample(rng));
  }
  return out;
}

/// <P2> of the Maier-Saupe distribution by composite Simpson on x = cos(theta) in [0, 1], the
/// exponent shifted by its maximum so nothing overflows.
double maier_saupe_s2_by_quadrature(double kappa) {
  const int n = 200000;
  const double top = kappa > 0 ? kappa : -0.5 * kappa;
  double num = 0.0, den = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = static_cast<double>(i) / n;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double f = std::exp(kappa * p2(x) - top);
    num += w * p2(x) * f;
    den += w * f;
  }
  return num / den;
}

/// CDF of |u.n| under Maier-Saupe, tabulated by the trapezoid rule (an independent route to
/// the distribution the sampler draws by rejection).
std::function<double(double)> maier_saupe_cdf(double kappa) {
  const int n = 100000;
  const double a = 1.5 * kappa, top = a > 0 ? a : 0.0;
  auto table = std::make_shared<std::vector<double>>(n + 1, 0.0);
  for (int i = 1; i <= n; ++i) {
    const double x0 = (i - 1.0) / n, x1 = 1.0 * i / n;
    (*table)[i] =
        (*table)[i - 1] + 0.5 * (std::exp(a * x0 * x0 - top) + std::exp(a * x1 * x1 - top)) / n;
  }
  const double total = table->back();
  return [=](double x) {  // n is a constant: clang refuses to list it, gcc needs it in reach
    const double s = std::clamp(x, 0.0, 1.0) * n;
    const int i = std::min(n - 1, static_cast<int>(s));
    return ((*table)[i] + (s - i) * ((*table)[i + 1] - (*table)[i])) / total;
  };
}

FibreRecipe recipe(double length, double diameter = 1.0,
                   OrientationDistribution o = OrientationDistribution::isotropic()) {
  FibreRecipe r;
  r.diameter = diameter;
  r.lengths = LengthDistribution::fixed(length);
  r.orientations = o;
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}
bool same_set(const FibreSet& a, const FibreSet& b) {
  return same_bits(a.centre, b.centre) && same_bits(a.axis, b.axis) &&
         same_bits(a.length, b.length) && same_bits(a.diameter, b.diameter);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Maier-Saupe and cone order.

TEST(FibreOrientation, MaierSaupeS2AgreesWithQuadrature) {
  // Both sides of the series / closed-form switch at |3 kappa / 2| = 1, and large |kappa|.
  const double edge = 2.0 / 3.0;
  for (const double kappa : {-40.0, -5.0, -edge * (1 + 1e-9), -edge * (1 - 1e-9), -0.1, 1e-6, 0.3,
                             edge * (1 - 1e-9), edge * (1 + 1e-9), 3.0, 4.6, 20.0, 100.0})
    EXPECT_NEAR(maier_saupe_s2(kappa), maier_saupe_s2_by_quadrature(kappa), 1e-11) << kappa;
  EXPECT_EQ(maier_saupe_s2(0.0), 0.0);
}

TEST(FibreOrientation, MaierSaupeKappaSolvesForS2) {
  // kappa(S2) from an independent solve (mpmath, 25 digits: adaptive quadrature of <P2> and
  // a secant root), the values in docs/fibres.md.
  const std::vector<std::pair<double, double>> reference = {
      {-0.45, -9.99998663121627}, {-0.4, -4.99134924804157}, {-0.2, -1.24947108729905},
      {0.1, 0.471827988437733},   {0.3, 1.34705709414616},   {0.5, 2.32399087939055},
      {0.8, 5.49371727778422},    {0.9, 10.3909815193192},   {0.99, 100.337869228814}};
  for (const auto& [s2, kappa] : reference)
    EXPECT_NEAR(maier_saupe_kappa(s2), kappa, 1e-10 * std::abs(kappa)) << s2;
  // Round trips to round-off, out to the ends of (-1/2, 1), where |kappa| is huge.
  for (const double s2 : {-0.4999999, -0.3, -1e-9, 1e-9, 0.6, 0.999, 0.999999})
    EXPECT_NEAR(maier_saupe_s2(maier_saupe_kappa(s2)), s2, 1e-13) << s2;
  EXPECT_EQ(maier_saupe_kappa(0.0), 0.0);
  EXPECT_LT(maier_saupe_kappa(-0.1), 0.0);
  // Asymptotics: 1 - S2 -> 1/kappa and S2 + 1/2 -> 1/(2 |kappa|), with no overflow.
  EXPECT_NEAR((1.0 - maier_saupe_s2(1e8)) * 1e8, 1.0, 1e-6);
  EXPECT_NEAR((maier_saupe_s2(-1e8) + 0.5) * 2e8, 1.0, 1e-6);
  EXPECT_EQ(maier_saupe_s2(1e300), 1.0);
  EXPECT_EQ(maier_saupe_s2(-1e300), -0.5);
  EXPECT_EQ(maier_saupe_s2(std::numeric_limits<double>::max()), 1.0);  // 1.5 kappa overflows
  EXPECT_EQ(maier_saupe_s2(-std::numeric_limits<double>::max()), -0.5);
  for (const double bad : {-0.5, 1.0, 1.2, -0.7, std::nan("")})
    expect_error([&] { maier_saupe_kappa(bad); }, {"s2", "(-0.5, 1)"});
}

TEST(FibreOrientation, ConeS2ClosedFormAndInverse) {
  for (const double theta : {1e-3, 0.1, 0.5, 1.0, 1.4, kPi / 2}) {
    // <P2> of cos(theta) uniform on [cos theta_c, 1], integrated by Simpson.
    const double c = std::cos(theta);
    const int n = 2000;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double x = c + (1 - c) * i / n;
      sum += ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0)) * p2(x);
    }
    EXPECT_NEAR(cone_s2(theta), sum / (3.0 * n), 1e-12) << theta;
    EXPECT_NEAR(cone_angle_for_s2(cone_s2(theta)), theta, 1e-9) << theta;
  }
  EXPECT_NEAR(cone_s2(kPi / 2), 0.0, 1e-15);
  for (const double bad : {0.0, -0.1, kPi / 2 + 1e-9, 3.0})
    expect_error([&] { cone_s2(bad); }, {"cone half angle", "(0, pi/2]"});
  for (const double bad : {-0.1, 1.0}) expect_error([&] { cone_angle_for_s2(bad); }, {"cone"});
}

TEST(FibreOrientation, IsotropicAxesAreUniformOnTheSphere) {
  // Through the generator itself: 10^5 soft-core fibres.
  const std::size_t n = 100000;
  const FibreSet f =
      soft_core_fibres(Box::cube(1000.0), recipe(10.0), FibreAmount::of_count(n), 5, 0);
  std::vector<double> uz, uz2, azimuth;
  for (const Vec3& u : f.axis) {
    EXPECT_NEAR(norm(u), 1.0, 1e-14);
    uz.push_back(u.z);
    uz2.push_back(u.z * u.z);
    azimuth.push_back(std::atan2(u.y, u.x));
  }
  // <u_z^2> = 1/3 with variance 1/5 - 1/9 = 4/45.
  EXPECT_NEAR(moments(uz2).mean, 1.0 / 3.0, 5.0 * std::sqrt(4.0 / 45.0 / n));
  EXPECT_LT(ks_distance(uz, [](double c) { return 0.5 * (c + 1.0); }), ks_limit(n));
  EXPECT_LT(ks_distance(azimuth, [](double p) { return (p + kPi) / (2 * kPi); }), ks_limit(n));
}

TEST(FibreOrientation, ConeAxesHaveTheAskedS2) {
  const std::size_t n = 100000;
  const Vec3 director = Vec3{1.0, 2.0, 2.0} / 3.0;
  for (const double theta : {0.3, 1.0, kPi / 2}) {
    const OrientationDistribution cone = OrientationDistribution::cone(theta, 3.0 * director);
    const std::vector<Vec3> axes = sample_axes(cone, n, 21);
    const double c = std::cos(theta);
    std::vector<double> x, order, sign;
    for (const Vec3& u : axes) {
      const double un = dot(u, director);
      ASSERT_GE(std::abs(un), c - 1e-12);
      x.push_back(std::abs(un));
      order.push_back(p2(un));
      sign.push_back(un > 0 ? 1.0 : 0.0);
    }
    const Moments m = moments(order);
    EXPECT_NEAR(m.mean, cone_s2(theta), mean_tolerance(m, n)) << theta;
    EXPECT_NEAR(cone.s2(), cone_s2(theta), 1e-15);
    EXPECT_NEAR(moments(sign).mean, 0.5, 5.0 * 0.5 / std::sqrt(1.0 * n));  // both senses
    if (theta < 1.5) {
      const NematicOrder q = nematic_order(axes);
      EXPECT_NEAR(q.s2, cone_s2(theta), mean_tolerance(m, n)) << theta;
      EXPECT_NEAR(std::abs(dot(q.director, director)), 1.0, 1e-3);
    }
    EXPECT_LT(ks_distance(x, [c](double v) { return (v - c) / (1.0 - c); }), ks_limit(n));
  }
  // By S2.
  const OrientationDistribution by_s2 = OrientationDistribution::cone_with_s2(0.7);
  EXPECT_NEAR(by_s2.s2(), 0.7, 1e-14);
  const Moments m = [&] {
    std::vector<double> order;
    for (const Vec3& u : sample_axes(by_s2, n, 22)) order.push_back(p2(u.z));
    return moments(order);
  }();
  EXPECT_NEAR(m.mean, 0.7, mean_tolerance(m, n));
}

TEST(FibreOrientation, MaierSaupeAxesHaveTheAskedS2AndShape) {
  const std::size_t n = 100000;
  for (const double s2 : {-0.4, -0.2, 0.3, 0.6, 0.9, 0.99}) {
    const Vec3 director = s2 < 0.5 ? Vec3{0, 0, 1} : Vec3{1, -1, 0.5} / 1.5;
    const OrientationDistribution ms = OrientationDistribution::maier_saupe(s2, director);
    EXPECT_NEAR(ms.s2(), s2, 1e-13);
    const std::vector<Vec3> axes = sample_axes(ms, n, 31);
    std::vector<double> x, order;
    for (const Vec3& u : axes) {
      x.push_back(std::abs(dot(u, director)));
      order.push_back(p2(dot(u, director)));
    }
    const Moments m = moments(order);
    EXPECT_NEAR(m.mean, s2, mean_tolerance(m, n)) << s2;
    const NematicOrder q = nematic_order(axes);
    if (s2 > 0) {
      // nematic_order's S2 is the largest eigenvalue of Q (same as <P2(u.n)> up to O(1/N)).
      EXPECT_NEAR(q.s2, s2, mean_tolerance(m, n)) << s2;
      EXPECT_NEAR(std::abs(dot(q.director, director)), 1.0, 1e-3);
    } else {
      // Planar order: Q = S2 (3 n n - I) / 2 has largest eigenvalue -S2 / 2, twice, normal to
      // n; the larger of that noisy pair sits above it by about the noise of the in-plane
      // entries of Q (each a mean of terms |1.5 u_a u_b| <= 1.5), hence the wider tolerance.
      EXPECT_NEAR(q.s2, -0.5 * s2, mean_tolerance(m, n) + 5.0 * 1.5 / std::sqrt(1.0 * n)) << s2;
      EXPECT_NEAR(dot(director, mat_vec(q.q_tensor, director)), s2, mean_tolerance(m, n));
    }
    EXPECT_LT(ks_distance(x, maier_saupe_cdf(ms.kappa)), ks_limit(n)) << s2;
  }
}

TEST(FibreOrientation, AlignedAndBadInput) {
  const OrientationDistribution a = OrientationDistribution::aligned({0, 3, 4});
  for (const Vec3& u : sample_axes(a, 10, 1)) EXPECT_EQ(u, (Vec3{0, 0.6, 0.8}));
  EXPECT_EQ(a.s2(), 1.0);
  expect_error([] { OrientationDistribution::aligned({0, 0, 0}); }, {"director"});
  expect_error([] { OrientationDistribution::maier_saupe(1.0); }, {"s2"});
  expect_error([] { OrientationDistribution::cone(0.0); }, {"cone half angle"});
  expect_error([] { OrientationDistribution::cone(2.0); }, {"cone half angle"});
}

// ---------------------------------------------------------------------------------------------
// Lengths and counts.

TEST(FibreLengths, DistributionsHaveTheAskedMeanAndSd) {
  const std::size_t n = 100000;
  auto draw = [=](const LengthDistribution& l, double d) {
    std::vector<double> out;
    for (std::size_t k = 0; k < n; ++k) {
      CounterRng rng(3, StreamId::fibre_generation, 0, k, 0);
      out.push_back(l.sample(rng, d));
    }
    return out;
  };
  // Uniform on [2, 8]: mean 5, sd 6 / sqrt(12).
  {
    const LengthDistribution u = LengthDistribution::uniform(2.0, 8.0);
    const std::vector<double> l = draw(u, 1.0);
    const Moments m = moments(l);
    EXPECT_NEAR(m.mean, 5.0, mean_tolerance(m, n));
    EXPECT_NEAR(m.sd, 6.0 / std::sqrt(12.0), sd_tolerance(m, n));
    EXPECT_GE(*std::min_element(l.begin(), l.end()), 2.0);
    EXPECT_LE(*std::max_element(l.begin(), l.end()), 8.0);
    EXPECT_EQ(u.mean_length(1.0), 5.0);
    EXPECT_EQ(u.max_length(), 8.0);
  }
  // Lognormal far above D: the asked mean 10 and sd 3.
  {
    const LengthDistribution ln = LengthDistribution::lognormal(10.0, 3.0);
    const Moments m = moments(draw(ln, 1.0));
    EXPECT_NEAR(m.mean, 10.0, mean_tolerance(m, n));
    EXPECT_NEAR(m.sd, 3.0, sd_tolerance(m, n));
    EXPECT_NEAR(ln.mean_length(1.0), 10.0, 1e-12);
    EXPECT_TRUE(std::isinf(ln.max_length()));
  }
  // Lognormal with 6.6% of its mass below D = 1: those are redrawn, and the mean is that of the
  // truncated distribution (3.155), which the untruncated mean 3 misses by ~5 tolerances.
  {
    const LengthDistribution ln = LengthDistribution::lognormal(3.0, 2.0);
    const std::vector<double> l = draw(ln, 1.0);
    const Moments m = moments(l);
    EXPECT_GE(*std::min_element(l.begin(), l.end()), 1.0);
    EXPECT_NEAR(m.mean, ln.mean_length(1.0), mean_tolerance(m, n));
    EXPECT_GT(ln.mean_length(1.0) - 3.0, 4.0 * mean_tolerance(m, n));
  }
  // Fixed.
  EXPECT_EQ(draw(LengthDistribution::fixed(7.0), 1.0), std::vector<double>(n, 7.0));
}

TEST(FibreLengths, BadLengthsNameTheParameter) {
  expect_error([] { LengthDistribution::fixed(0.5).validate(1.0); }, {"L = 0.5", "L/D"});
  expect_error([] { LengthDistribution::uniform(0.5, 3.0).validate(1.0); }, {"length_min"});
  expect_error([] { LengthDistribution::uniform(5.0, 3.0).validate(1.0); }, {"length_max"});
  expect_error([] { LengthDistribution::lognormal(-1.0, 1.0).validate(1.0); }, {"length_mean"});
  expect_error([] { LengthDistribution::lognormal(5.0, -1.0).validate(1.0); }, {"length_sd"});
  // Median 2 / sqrt(1 + 9) = 0.63 < D.
  expect_error([] { LengthDistribution::lognormal(2.0, 6.0).validate(1.0); }, {"median"});
  EXPECT_NO_THROW(LengthDistribution::fixed(1.0).validate(1.0));  // L = D: a sphere
}

TEST(FibreCounts, EtaGivesTheCountFromTheExactMeanVolume) {
  const Box box = Box::cube(40.0);
  const double v = kPi * (10.0 - 1.0) / 4.0 + kPi / 6.0;  // L = 10, D = 1
  const FibreSet f = soft_core_fibres(box, recipe(10.0), FibreAmount::of_measure(0.5), 1, 0);
  EXPECT_EQ(f.size(), static_cast<std::size_t>(std::llround(0.5 * box.volume() / v)));
  EXPECT_NEAR(f.total_volume() / box.volume(), 0.5, 1e-3);
  check_fibres(f, 0.0, "test");
  // Polydisperse: N from the distribution's mean volume, not the sample's.
  FibreRecipe r = recipe(1.0, 0.5);
  r.lengths = LengthDistribution::uniform(1.0, 9.0);  // <L> = 5
  const double v_uniform = kPi * 0.25 * (5.0 - 0.5) / 4.0 + kPi * 0.125 / 6.0;
  EXPECT_EQ(fibre_count_for_measure(box, r, 1.5, "eta"),
            static_cast<std::size_t>(std::llround(1.5 * box.volume() / v_uniform)));
  const FibreSet g = soft_core_fibres(box, r, FibreAmount::of_measure(1.5), 2, 0);
  EXPECT_EQ(g.size(), fibre_count_for_measure(box, r, 1.5, "eta"));
  // Centres uniform: the mean of each coordinate is the box centre, to 5 standard errors.
  for (int d = 0; d < 3; ++d) {
    std::vector<double> c;
    for (const Vec3& x : g.centre) c.push_back(x[d]);
    EXPECT_NEAR(moments(c).mean, 20.0, 5.0 * 40.0 / std::sqrt(12.0 * g.size()));
  }
}

TEST(FibreCounts, BadRequestsAreRefused) {
  const Box box = Box::cube(30.0);
  auto soft = [&](const FibreRecipe& r, FibreAmount a) { soft_core_fibres(box, r, a, 1, 0); };
  auto rsa = [&](const FibreRecipe& r, FibreAmount a) { overlap_free_fibres(box, r, a, 1, 0); };
  expect_error([&] { soft(recipe(10.0, 0.0), FibreAmount::of_count(5)); }, {"diameter"});
  expect_error([&] { soft(recipe(10.0, -1.0), FibreAmount::of_count(5)); }, {"diameter"});
  expect_error([&] { rsa(recipe(10.0, std::nan("")), FibreAmount::of_count(5)); }, {"diameter"});
  expect_error([&] { soft(recipe(0.5), FibreAmount::of_count(5)); }, {"L/D"});
  expect_error([&] { soft(recipe(10.0), FibreAmount::of_measure(0.0)); }, {"eta", "> 0"});
  expect_error([&] { soft(recipe(10.0), FibreAmount::of_measure(-1.0)); }, {"eta"});
  expect_error([&] { rsa(recipe(10.0), FibreAmount::of_measure(0.0)); }, {"phi", "> 0"});
  expect_error([&] { soft(recipe(10.0), FibreAmount::of_count(0)); }, {"zero fibres"});
  expect_error([&] { soft(recipe(10.0), FibreAmount::of_measure(1e-6)); }, {"less than one"});
  // A periodic box not longer than the fibres.
  expect_error([&] { soft(recipe(30.0), FibreAmount::of_count(5)); }, {"own periodic image"});
  expect_error([&] { rsa(recipe(31.0), FibreAmount::of_count(5)); }, {"own periodic image"});
  // Bounded along that axis, the fibre may be as long as the box (RSA keeps it inside).
  const Box walls({0, 0, 0}, {40, 40, 30}, {true, true, false});
  EXPECT_EQ(overlap_free_fibres(walls, recipe(30.0), FibreAmount::of_count(3), 1, 0).size(), 3u);
  // Estimate, then refuse: far too many fibres, a phi above the densest packing.
  expect_error(
      [&] { soft_core_fibres(Box::cube(1e4), recipe(1.0), FibreAmount::of_measure(1.0), 1, 0); },
      {"more than"});
  expect_error([&] { soft(recipe(10.0), FibreAmount::of_count(200000000)); }, {"more than"});
  expect_error([&] { rsa(recipe(5.0), FibreAmount::of_measure(0.875)); }, {"densest"});
  EXPECT_NEAR(spherocylinder_close_packing(1.0), kPi / std::sqrt(18.0), 1e-15);
  EXPECT_NEAR(spherocylinder_close_packing(1e9), kPi / std::sqrt(12.0), 1e-8);
}

TEST(FibreCounts, MemoryEstimateCoversTheReturnedSet) {
  // The estimate counts the returned set plus the working arrays: at least the set's own bytes.
  const FibreSet f =
      soft_core_fibres(Box::cube(100.0), recipe(10.0), FibreAmount::of_count(1000), 1, 0);
  const double set_bytes = f.centre.capacity() * sizeof(Vec3) + f.axis.capacity() * sizeof(Vec3) +
                           f.length.capacity() * sizeof(double) +
                           f.diameter.capacity() * sizeof(double);
  EXPECT_GE(fibre_generation_bytes(1000, false), set_bytes);
  EXPECT_LE(fibre_generation_bytes(1000, false), 2.0 * set_bytes);
  EXPECT_GT(fibre_generation_bytes(1000, true), 2.0 * fibre_generation_bytes(1000, false));
}

// ---------------------------------------------------------------------------------------------
// Overlap-free insertion.

TEST(OverlapFreeFibres, NoOverlapsAndTheAskedCount) {
  struct Case {
    const char* name;
    Box box;
    FibreRecipe recipe;
    double phi;
  };
  FibreRecipe uniform = recipe(1.0);
  uniform.lengths = LengthDistribution::uniform(2.0, 12.0);
  FibreRecipe lognormal = recipe(1.0, 0.8);
  lognormal.lengths = LengthDistribution::lognormal(6.0, 2.0);
  lognormal.orientations = OrientationDistribution::maier_saupe(0.5, {1, 0, 0});
  const std::vector<Case> cases = {
      {"L/D 10", Box::cube(30.0), recipe(10.0), 0.15},
      {"spheres", Box::cube(8.0), recipe(1.0), 0.30},
      // One cell along every axis: each neighbour is met through its images.
      {"L/D 20 in a 1.05 L box", Box::cube(21.0), recipe(20.0), 0.05},
      {"L/D 5 aligned", Box::cube(15.0), recipe(5.0, 1.0, OrientationDistribution::aligned()),
       0.30},
      {"uniform 2..12", Box::cube(25.0), uniform, 0.15},
      {"lognormal, walls along z", Box({0, 0, 0}, {30, 30, 20}, {true, true, false}), lognormal,
       0.12},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const FibreAmount amount = FibreAmount::of_measure(c.phi);
    const FibreSet f = overlap_free_fibres(c.box, c.recipe, amount, 7, 0);
    ASSERT_EQ(f.size(), fibre_count_for_measure(c.box, c.recipe, c.phi, "phi"));
    EXPECT_GT(f.size(), 25u);
    EXPECT_GT(smallest_gap_oracle(f), 0.0);
    expect_inside(f);
    check_fibres(f, 0.0, "test");
    // The oracle sees overlaps when there are some: soft-core fibres at the same density.
    if (f.size() < 350) {
      EXPECT_LT(smallest_gap_oracle(soft_core_fibres(c.box, c.recipe, amount, 7, 0)), 0.0);
    }
  }
}

TEST(OverlapFreeFibres, UnreachablePhiStopsWithTheReachedPhi) {
  // L/D = 5 at phi = 0.6: below the densest packing (0.879), far above where insertion jams.
  OverlapFreeOptions options;
  options.max_attempts_per_fibre = 2000;
  expect_error(
      [&] {
        overlap_free_fibres(Box::cube(15.0), recipe(5.0), FibreAmount::of_measure(0.6), 3, 0,
                            options);
      },
      {"stalled", "phi reached", "of the 0.6000 asked", "attempts in all", "nematic lattice"});
  // Or fill to the stall and keep what was placed.
  options.keep_when_stalled = true;
  const FibreSet jammed = overlap_free_fibres(Box::cube(15.0), recipe(5.0),
                                              FibreAmount::of_measure(0.6), 3, 0, options);
  const std::size_t asked = fibre_count_for_measure(Box::cube(15.0), recipe(5.0), 0.6, "phi");
  EXPECT_LT(jammed.size(), asked);
  EXPECT_GT(jammed.total_volume() / jammed.box.volume(), 0.15);
  EXPECT_GT(smallest_gap_oracle(jammed), 0.0);
  options.max_attempts_per_fibre = 0;
  expect_error(
      [&] {
        overlap_free_fibres(Box::cube(15.0), recipe(5.0), FibreAmount::of_count(3), 3, 0, options);
      },
      {"max_attempts_per_fibre"});
}

// ---------------------------------------------------------------------------------------------
// Reproducibility.

TEST(FibreGeneration, SameSeedSameSetOtherRealisationOtherSet) {
  FibreRecipe r = recipe(1.0);
  r.lengths = LengthDistribution::lognormal(8.0, 2.0);
  r.orientations = OrientationDistribution::maier_saupe(0.4);
  const Box box = Box::cube(40.0);
  const FibreAmount amount = FibreAmount::of_measure(0.1);
  const FibreSet a = soft_core_fibres(box, r, amount, 11, 0);
  EXPECT_TRUE(same_set(a, soft_core_fibres(box, r, amount, 11, 0)));
  const FibreSet other = soft_core_fibres(box, r, amount, 11, 1);
  EXPECT_FALSE(same_bits(a.centre, other.centre));
  EXPECT_FALSE(same_bits(a.axis, other.axis));
  EXPECT_FALSE(same_bits(a.length, other.length));
  EXPECT_FALSE(same_bits(a.centre, soft_core_fibres(box, r, amount, 12, 0).centre));
  // Fibre k's draws are its own: the first 50 of 100 are the 50 of a 50-fibre set.
  const FibreSet fifty = soft_core_fibres(box, r, FibreAmount::of_count(50), 11, 0);
  const FibreSet hundred = soft_core_fibres(box, r, FibreAmount::of_count(100), 11, 0);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(fifty.centre[k], hundred.centre[k]);
    EXPECT_EQ(fifty.axis[k], hundred.axis[k]);
    EXPECT_EQ(fifty.length[k], hundred.length[k]);
  }

  const FibreSet p = overlap_free_fibres(box, r, amount, 11, 0);
  EXPECT_TRUE(same_set(p, overlap_free_fibres(box, r, amount, 11, 0)));
  EXPECT_FALSE(same_bits(p.centre, overlap_free_fibres(box, r, amount, 11, 1).centre));
  // Rejections move centres only: the lengths and axes are those of the soft-core set.
  EXPECT_TRUE(same_bits(p.length, a.length));
  EXPECT_TRUE(same_bits(p.axis, a.axis));
}
