#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"

using namespace mesopart;

namespace {

struct Ballistic {
  std::vector<std::int64_t> tags;
  std::vector<Vec3> x0, v;
};

Ballistic make_ballistic(std::size_t n, Vec3 drift) {
  CounterRng rng(5, StreamId::initial_velocities, 0);
  Ballistic b;
  for (std::size_t i = 0; i < n; ++i) {
    b.tags.push_back(static_cast<std::int64_t>(1000 + 7 * i));
    b.x0.push_back({10 * rng.uniform(), 10 * rng.uniform(), 10 * rng.uniform()});
    b.v.push_back(Vec3{rng.normal(), 0.5 * rng.normal(), 2.0 * rng.normal()} + drift);
  }
  return b;
}

// The frame at time t, in an order shuffled differently for every frame.
void frame_at(const Ballistic& b, double t, std::uint64_t shuffle_key,
              std::vector<std::int64_t>& tags, std::vector<Vec3>& x) {
  const std::size_t n = b.tags.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  CounterRng rng(11, StreamId::random_insertion, shuffle_key);
  for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng.next_u64() % (i + 1)]);
  tags.resize(n);
  x.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    tags[k] = b.tags[order[k]];
    x[k] = b.x0[order[k]] + t * b.v[order[k]];
  }
}

Vec3 mean_square_components(const std::vector<Vec3>& v, bool remove_mean) {
  Vec3 mean{0, 0, 0};
  if (remove_mean) {
    for (const auto& u : v) mean += u;
    mean /= static_cast<double>(v.size());
  }
  Vec3 sq{0, 0, 0};
  for (const auto& u : v) sq += hadamard(u - mean, u - mean);
  return sq / static_cast<double>(v.size());
}

}  // namespace

// x = x0 + v t: MSD(t) = <v^2> t^2 per axis, whatever order the particles come in.
TEST(Msd, BallisticEqualsMeanSquareVelocityTimesTSquaredAfterShuffling) {
  const Ballistic b = make_ballistic(300, {0.3, -0.2, 0.1});
  for (const bool remove_drift : {false, true}) {
    MsdAccumulator msd(MsdOrigins::single, remove_drift);
    std::vector<std::int64_t> tags;
    std::vector<Vec3> x;
    for (int f = 0; f <= 12; ++f) {
      frame_at(b, 2.0 + 0.5 * f, f, tags, x);
      msd.add_frame(2.0 + 0.5 * f, tags, x);
    }
    const Vec3 v2 = mean_square_components(b.v, remove_drift);
    const auto points = msd.results();
    ASSERT_EQ(points.size(), 13u);
    for (int f = 0; f <= 12; ++f) {
      const double t = 0.5 * f;
      const MsdPoint& p = points[f];
      EXPECT_DOUBLE_EQ(p.lag, t);
      EXPECT_NEAR(p.msd_x, v2.x * t * t, 1e-12 * (1 + v2.x * t * t));
      EXPECT_NEAR(p.msd_y, v2.y * t * t, 1e-12 * (1 + v2.y * t * t));
      EXPECT_NEAR(p.msd_z, v2.z * t * t, 1e-12 * (1 + v2.z * t * t));
      EXPECT_NEAR(p.msd, (v2.x + v2.y + v2.z) * t * t, 1e-12 * (1 + p.msd));
      EXPECT_EQ(p.n_origins, 1);
    }
  }
}

// A shared drift added to every particle disappears with drift removal on.
TEST(Msd, DriftRemovalCancelsCommonMotion) {
  const Ballistic still = make_ballistic(100, {0, 0, 0});
  Ballistic drifting = still;
  for (auto& v : drifting.v) v += Vec3{3.0, -1.0, 0.5};
  MsdAccumulator a(MsdOrigins::single, true), c(MsdOrigins::single, true),
      raw(MsdOrigins::single, false);
  std::vector<std::int64_t> tags;
  std::vector<Vec3> x;
  for (int f = 0; f < 5; ++f) {
    frame_at(still, f, f, tags, x);
    a.add_frame(f, tags, x);
    frame_at(drifting, f, 50 + f, tags, x);
    c.add_frame(f, tags, x);
    raw.add_frame(f, tags, x);
  }
  for (int f = 0; f < 5; ++f) {
    EXPECT_NEAR(a.results()[f].msd, c.results()[f].msd, 1e-9);
  }
  EXPECT_GT(raw.results()[4].msd, c.results()[4].msd + 100.0);
}

// For a linear drift every origin gives the same displacement at a given lag, so the
// all-origins average equals the single-origin curve, with F - k origins at lag k.
TEST(Msd, AllOriginsAgreesWithSingleOriginOnLinearDrift) {
  const Ballistic b = make_ballistic(200, {0.1, 0.2, 0.3});
  MsdAccumulator single(MsdOrigins::single), all(MsdOrigins::all);
  std::vector<std::int64_t> tags;
  std::vector<Vec3> x;
  const int n_frames = 9;
  for (int f = 0; f < n_frames; ++f) {
    frame_at(b, 0.25 * f, f, tags, x);
    single.add_frame(0.25 * f, tags, x);
    all.add_frame(0.25 * f, tags, x);
  }
  const auto s = single.results(), a = all.results();
  ASSERT_EQ(a.size(), static_cast<std::size_t>(n_frames));
  for (int k = 0; k < n_frames; ++k) {
    EXPECT_NEAR(a[k].lag, s[k].lag, 1e-12);
    EXPECT_NEAR(a[k].msd, s[k].msd, 1e-10 * (1 + s[k].msd));
    EXPECT_NEAR(a[k].msd_z, s[k].msd_z, 1e-10 * (1 + s[k].msd_z));
    EXPECT_EQ(a[k].n_origins, n_frames - k);
  }
}

// A hand-worked all-origins average: one particle in 1D at x = 0, 1, 3 (drift removal off).
// Lag 1: ((1-0)^2 + (3-1)^2)/2 = 2.5; lag 2: 9.
TEST(Msd, AllOriginsWindowAverageByHand) {
  MsdAccumulator msd(MsdOrigins::all, false);
  const std::vector<std::int64_t> tag{42};
  const double xs[3] = {0.0, 1.0, 3.0};
  for (int f = 0; f < 3; ++f) {
    const std::vector<Vec3> x{{xs[f], 0.0, 0.0}};
    msd.add_frame(10.0 + 2.0 * f, tag, x);
  }
  const auto p = msd.results();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].msd, 0.0);
  EXPECT_DOUBLE_EQ(p[1].lag, 2.0);
  EXPECT_DOUBLE_EQ(p[1].msd, 2.5);
  EXPECT_DOUBLE_EQ(p[1].msd_x, 2.5);
  EXPECT_DOUBLE_EQ(p[1].msd_y, 0.0);
  EXPECT_EQ(p[1].n_origins, 2);
  EXPECT_DOUBLE_EQ(p[2].lag, 4.0);
  EXPECT_DOUBLE_EQ(p[2].msd, 9.0);
  std::ostringstream out;
  msd.write_csv(out);
  EXPECT_EQ(out.str(),
            "lag,msd,msd_x,msd_y,msd_z,n_origins\n0,0,0,0,0,3\n2,2.5,2.5,0,0,2\n4,9,9,0,0,1\n");
}

TEST(Msd, RejectsChangedTagSetsAndBadTimes) {
  const std::vector<std::int64_t> tags{1, 2, 3};
  const std::vector<Vec3> x(3);
  MsdAccumulator msd;
  msd.add_frame(0.0, tags, x);
  const std::vector<std::int64_t> other{1, 2, 4}, dup{1, 2, 2}, fewer{1, 2};
  const std::vector<Vec3> x2(2);
  EXPECT_THROW(msd.add_frame(1.0, other, x), Error);
  EXPECT_THROW(msd.add_frame(1.0, dup, x), Error);
  EXPECT_THROW(msd.add_frame(1.0, fewer, x2), Error);
  EXPECT_THROW(msd.add_frame(1.0, tags, x2), Error);
  EXPECT_THROW(msd.add_frame(0.0, tags, x), Error);  // time must increase
  EXPECT_EQ(msd.frames(), 1u);
  MsdAccumulator first_dup;
  EXPECT_THROW(first_dup.add_frame(0.0, dup, x), Error);

  // All origins need evenly spaced frames.
  MsdAccumulator uneven(MsdOrigins::all);
  for (const double t : {0.0, 1.0, 2.5, 3.0}) uneven.add_frame(t, tags, x);
  EXPECT_THROW(uneven.results(), Error);
}

// The state saved mid-run and restored gives the same curve as an uninterrupted run.
TEST(Msd, SaveLoadContinuesExactly) {
  CounterRng rng(3, StreamId::langevin, 0);
  const std::size_t n = 50;
  std::vector<std::int64_t> tags(n);
  for (std::size_t i = 0; i < n; ++i) tags[i] = static_cast<std::int64_t>(i) * 3 - 20;
  std::vector<std::vector<Vec3>> frames;
  std::vector<Vec3> walk(n);
  for (int f = 0; f < 10; ++f) {
    for (auto& p : walk) p += Vec3{rng.normal(), rng.normal(), rng.normal()};
    frames.push_back(walk);
  }
  for (const MsdOrigins mode : {MsdOrigins::single, MsdOrigins::all}) {
    MsdAccumulator uninterrupted(mode), first(mode);
    for (int f = 0; f < 10; ++f) {
      uninterrupted.add_frame(0.1 * f, tags, frames[f]);
      if (f < 4) first.add_frame(0.1 * f, tags, frames[f]);
    }
    ByteWriter writer;
    first.save_state(writer);
    MsdAccumulator resumed(mode);
    ByteReader reader(writer.bytes());
    resumed.load_state(reader);
    EXPECT_TRUE(reader.at_end());
    for (int f = 4; f < 10; ++f) resumed.add_frame(0.1 * f, tags, frames[f]);
    std::ostringstream a, b;
    resumed.write_csv(a);
    uninterrupted.write_csv(b);
    EXPECT_EQ(a.str(), b.str());
    EXPECT_GT(resumed.results().back().msd, 1.0);
    // The restored tag index still refuses a foreign tag.
    std::vector<std::int64_t> wrong = tags;
    wrong[0] = 12345;
    EXPECT_THROW(resumed.add_frame(5.0, wrong, frames[0]), Error);

    MsdAccumulator other_mode(mode == MsdOrigins::single ? MsdOrigins::all : MsdOrigins::single);
    ByteReader again(writer.bytes());
    EXPECT_THROW(other_mode.load_state(again), Error);
  }
}

// MSD = 6 D t + 0.3 + noise: the fit recovers D within its own error bar, and the error bar
// matches the textbook value sigma / (6 sqrt(Sxx)).
TEST(DiffusionFit, RecoversDiffusionFromNoisyLine) {
  const double diffusion = 0.37, noise = 0.05;
  CounterRng rng(8, StreamId::langevin, 1);
  std::vector<double> lags, msd;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.05 * k;
    lags.push_back(t);
    msd.push_back(6.0 * diffusion * t + 0.3 + noise * rng.normal());
  }
  const DiffusionFit fit = fit_diffusion(lags, msd, 1.0, 9.0);
  EXPECT_EQ(fit.n_points, 161u);
  EXPECT_DOUBLE_EQ(fit.t_min, 1.0);
  EXPECT_DOUBLE_EQ(fit.t_max, 9.0);
  double sxx = 0;
  for (int k = 20; k <= 180; ++k) sxx += (0.05 * k - 5.0) * (0.05 * k - 5.0);
  const double expected_error = noise / (6.0 * std::sqrt(sxx));
  EXPECT_NEAR(fit.diffusion_error, expected_error, 0.2 * expected_error);
  EXPECT_NEAR(fit.diffusion, diffusion, 4.0 * expected_error);
  EXPECT_NEAR(fit.intercept, 0.3, 0.05);

  // In 2D the same slope means a 3/2 times larger D.
  const DiffusionFit fit2 = fit_diffusion(lags, msd, 1.0, 9.0, 2);
  EXPECT_NEAR(fit2.diffusion, 1.5 * fit.diffusion, 1e-12);

  // From MSD rows directly.
  std::vector<MsdPoint> points;
  for (std::size_t i = 0; i < lags.size(); ++i) points.push_back({lags[i], msd[i], 0, 0, 0, 1});
  EXPECT_DOUBLE_EQ(fit_diffusion(points, 1.0, 9.0).diffusion, fit.diffusion);
}

TEST(DiffusionFit, RejectsNarrowWindowNamingTheRange) {
  const std::vector<double> lags{0, 1, 2, 3, 4}, msd{0, 6, 12, 18, 24};
  EXPECT_NEAR(fit_diffusion(lags, msd, 1.0, 3.0).diffusion, 1.0, 1e-12);
  try {
    fit_diffusion(lags, msd, 3.5, 10.0);
    FAIL() << "a window with one point was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("[3.5, 10]"), std::string::npos) << what;
    EXPECT_NE(what.find("from 0 to 4"), std::string::npos) << what;
  }
  EXPECT_THROW(fit_diffusion(lags, msd, 3.0, 1.0), Error);
  EXPECT_THROW(fit_diffusion(lags, msd, 0.0, 4.0, 4), Error);
}
