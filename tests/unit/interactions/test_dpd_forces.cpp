// DPD pair forces: the Groot-Warren conservative kernel (F = -dU/dr, closed form, zero at
// r_c), the dissipative + random pair force on two particles (exact antisymmetry, the closed
// form with its theta, periodic images, half vs full list, virial), the pair random number
// (symmetric in the tags, zero mean, unit variance, uncorrelated across steps) and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"
#include "mesopart/interactions/kernels/dpd_conservative.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

constexpr double kGamma = 4.5;
constexpr double kKT = 1.0;

TEST(DpdConservative, ForceIsMinusGradientAndClosedForm) {
  const auto p = DpdConservative::make(25.0, 1.0);
  EXPECT_EQ(std::string(DpdConservative::name), "dpd_conservative");
  for (int k = 1; k < 50; ++k) {
    const double r = 0.02 * k;
    const double h = 1e-6;
    double fr, e, fr_p, e_p, fr_m, e_m;
    ASSERT_TRUE(DpdConservative::evaluate(r * r, p, fr, e));
    ASSERT_TRUE(DpdConservative::evaluate((r + h) * (r + h), p, fr_p, e_p));
    ASSERT_TRUE(DpdConservative::evaluate((r - h) * (r - h), p, fr_m, e_m));
    EXPECT_NEAR(fr * r, -(e_p - e_m) / (2 * h), 1e-7) << "r = " << r;
    EXPECT_NEAR(fr * r, 25.0 * (1.0 - r), 1e-12) << "r = " << r;
    EXPECT_NEAR(e, 12.5 * (1.0 - r) * (1.0 - r), 1e-12) << "r = " << r;
  }
  // Another a and r_c: U = (a r_c / 2)(1 - r/r_c)^2.
  const auto q = DpdConservative::make(18.0, 1.3);
  double fr, e;
  ASSERT_TRUE(DpdConservative::evaluate(0.65 * 0.65, q, fr, e));
  EXPECT_NEAR(fr * 0.65, 9.0, 1e-12);
  EXPECT_NEAR(e, 0.5 * 18.0 * 1.3 * 0.25, 1e-12);
  // Continuous at r_c, out of range beyond, finite (no NaN) at r = 0.
  ASSERT_TRUE(DpdConservative::evaluate(0.999999 * 0.999999, p, fr, e));
  EXPECT_LT(std::abs(fr), 1e-4);
  EXPECT_LT(e, 1e-10);
  EXPECT_FALSE(DpdConservative::evaluate(1.0, p, fr, e));
  ASSERT_TRUE(DpdConservative::evaluate(0.0, p, fr, e));
  EXPECT_EQ(fr, 0.0);
  EXPECT_EQ(e, 12.5);
}

TEST(DpdConservative, WorksAsPairInteraction) {
  PairTable<DpdConservative::Params> table(2, DpdConservative::make(25.0, 1.0));
  table.set(0, 1, DpdConservative::make(40.0, 1.0));
  const PairInteraction<DpdConservative> pair(table);
  EXPECT_EQ(pair.name(), "dpd_conservative");
  EXPECT_EQ(pair.cutoff(1, 0), 1.0);
  EXPECT_NEAR(pair.pair_energy(0, 1, 0.25), 20.0 * 0.25, 1e-12);
  EXPECT_NEAR(pair.pair_energy(1, 1, 0.25), 12.5 * 0.25, 1e-12);
}

// Two particles (tags 7 and 3) in a periodic cube of side 6 with ghosts and a list built as
// Simulation does (through a ForceEvaluator).
struct TwoParticles {
  System system;
  ForceEvaluator evaluator;

  TwoParticles(const Vec3& x0, const Vec3& x1, const Vec3& v0, const Vec3& v1,
               NeighborStorage storage = NeighborStorage::half) {
    system.box = Box::cube(6.0);
    system.species.add({"A", 1.0, 0.5});
    system.seed = 12345;
    system.step = 77;
    system.dt = 0.04;
    system.particles.add(x0, v0, 1.0, 0.5, 0, 7);
    system.particles.add(x1, v1, 1.0, 0.5, 0, 3);
    evaluator = ForceEvaluator(NeighborList(0.3, storage));
    evaluator.list().set_species_cutoffs(PairTable<double>(1, 1.0));
    evaluator.rebuild(system);
  }
  const NeighborList& list() const { return evaluator.list(); }
  ForceTally forces(DpdThermostat& dpd, bool virial = false) {
    evaluator.update_ghosts(system);
    return evaluator.compute(system, {false, virial}, dpd);
  }
};

DpdThermostat make_thermostat(double gamma = kGamma, double kT = kKT, double exponent = 1.0) {
  return DpdThermostat(PairTable<DpdThermostatParams>(1, {gamma, kT, 1.0, exponent}));
}

// The force on particle 0 from the formula, with the theta the interaction must use.
Vec3 expected_force(const TwoParticles& two, double gamma, double kT, double exponent,
                    bool with_random = true) {
  const ParticleData& p = two.system.particles;
  const Vec3 d = p.x[0] - p.x[1];
  const double r = norm(d);
  const Vec3 e = d / r;
  const double w = std::pow(1.0 - r, exponent);
  const double theta = DpdThermostat::pair_random(two.system.seed, two.system.step, 7, 3);
  const double sigma = std::sqrt(2.0 * gamma * kT);
  const double random = with_random ? sigma * w * theta / std::sqrt(two.system.dt) : 0.0;
  return e * (-gamma * w * w * dot(e, p.v[0] - p.v[1]) + random);
}

TEST(DpdThermostat, PairForceIsAntisymmetricAndMatchesFormula) {
  TwoParticles two({1.0, 1.0, 1.0}, {1.5, 1.3, 1.2}, {0.3, -0.2, 0.5}, {-0.4, 0.1, 0.0});
  DpdThermostat dpd = make_thermostat();
  EXPECT_EQ(dpd.name(), "dpd_thermostat");
  EXPECT_EQ(dpd.cutoff(0, 0), 1.0);
  two.forces(dpd);
  const ParticleData& p = two.system.particles;
  EXPECT_EQ(p.f[0], -p.f[1]);  // exactly, random term included
  const Vec3 want = expected_force(two, kGamma, kKT, 1.0);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p.f[0][d], want[d], 1e-12 * norm(want));
  // The force is central: parallel to x_0 - x_1.
  EXPECT_LT(norm(cross(p.f[0], p.x[0] - p.x[1])), 1e-12 * norm(p.f[0]));
}

TEST(DpdThermostat, RandomTermAloneIsAntisymmetricAndNonZero) {
  // Equal velocities: F^D = 0, only the random force is left.
  TwoParticles two({2.0, 2.0, 2.0}, {2.4, 2.2, 1.9}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5});
  DpdThermostat dpd = make_thermostat();
  two.forces(dpd);
  const ParticleData& p = two.system.particles;
  EXPECT_GT(norm(p.f[0]), 1e-3);
  EXPECT_EQ(p.f[0], -p.f[1]);
  const Vec3 want = expected_force(two, kGamma, kKT, 1.0);
  EXPECT_NEAR(p.f[0].x, want.x, 1e-12 * norm(want));
  // A new step draws a new theta.
  const Vec3 f_step77 = p.f[0];
  two.system.step = 78;
  two.forces(dpd);
  EXPECT_NE(p.f[0], f_step77);
  EXPECT_EQ(p.f[0], -p.f[1]);
}

TEST(DpdThermostat, PairAcrossPeriodicBoundaryAndFullListAgree) {
  // The pair sits across the x face: the half list holds it as a local-ghost pair.
  const Vec3 x0{0.1, 3.0, 3.0}, x1{5.6, 3.2, 2.9}, v0{1.0, 0.2, -0.3}, v1{-0.5, 0.0, 0.4};
  TwoParticles half(x0, x1, v0, v1, NeighborStorage::half);
  TwoParticles full(x0, x1, v0, v1, NeighborStorage::full);
  DpdThermostat dpd = make_thermostat();
  const ForceTally th = half.forces(dpd, true);
  const ForceTally tf = full.forces(dpd, true);
  const ParticleData& ph = half.system.particles;
  const ParticleData& pf = full.system.particles;
  EXPECT_GT(norm(ph.f[0]), 1e-3);
  EXPECT_EQ(ph.f[0], -ph.f[1]);
  // A full list computes the pair from both sides with x_i - image(x_j) and x_j - image(x_i),
  // which differ in the last bits across a periodic face: antisymmetric to round-off only.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pf.f[0][k], -pf.f[1][k], 1e-13 * norm(pf.f[0]));
  // Minimum-image formula: x0 - x1 = (0.5, -0.2, 0.1).
  const Vec3 d{0.5, -0.2, 0.1};
  const double r = norm(d);
  const Vec3 e = d / r;
  const double w = 1.0 - r;
  const double theta = DpdThermostat::pair_random(12345, 77, 3, 7);
  const Vec3 want =
      e * (-kGamma * w * w * dot(e, v0 - v1) + std::sqrt(2 * kGamma * kKT) * w * theta / 0.2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(ph.f[0][k], want[k], 1e-12 * norm(want));
    EXPECT_NEAR(pf.f[0][k], want[k], 1e-12 * norm(want));
  }
  // Virial r_ij (x) f_ij, the same from both list kinds, no energy.
  Mat3 w_want;
  w_want.add_outer(d, want);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      EXPECT_NEAR(th.virial(a, b), w_want(a, b), 1e-12 * norm(want)) << a << b;
      EXPECT_NEAR(tf.virial(a, b), w_want(a, b), 1e-12 * norm(want)) << a << b;
    }
  EXPECT_EQ(th.energy, 0.0);
}

TEST(DpdThermostat, WeightExponentAndBenchmarkVariantAndDisable) {
  TwoParticles two({1.0, 1.0, 1.0}, {1.3, 1.4, 0.8}, {0.3, -0.2, 0.5}, {-0.4, 0.1, 0.0});
  DpdThermostat half_power = make_thermostat(3.0, 0.7, 0.5);
  two.forces(half_power);
  const ParticleData& p = two.system.particles;
  Vec3 want = expected_force(two, 3.0, 0.7, 0.5);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p.f[0][d], want[d], 1e-12 * norm(want));

  // Benchmark-only variant: F^D alone.
  DpdThermostat dpd = make_thermostat();
  two.system.particles.zero_forces();
  ForceTally t;
  dpd.compute_without_random_for_benchmark(two.system, two.list(), {}, t);
  two.evaluator.fold_forces(two.system.particles);
  want = expected_force(two, kGamma, kKT, 1.0, false);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p.f[0][d], want[d], 1e-12 * norm(want));

  // Disabled (Shardlow does D and R itself): no force, the cut-off stays.
  dpd.set_enabled(false);
  EXPECT_FALSE(dpd.enabled());
  two.forces(dpd);
  EXPECT_EQ(p.f[0], Vec3{});
  EXPECT_EQ(dpd.cutoff(0, 0), 1.0);
}

TEST(DpdThermostat, FusedConservativeTermEqualsSeparateKernel) {
  // One DpdThermostat with a = 25 against PairInteraction<DpdConservative> + DpdThermostat
  // (a = 0): the same forces, energy and virial; disabled, only F^C is left.
  TwoParticles fused_two({1.0, 1.0, 1.0}, {1.5, 1.3, 1.2}, {0.3, -0.2, 0.5}, {-0.4, 0.1, 0.0});
  TwoParticles split_two({1.0, 1.0, 1.0}, {1.5, 1.3, 1.2}, {0.3, -0.2, 0.5}, {-0.4, 0.1, 0.0});
  DpdThermostatParams with_a{kGamma, kKT, 1.0, 1.0};
  with_a.a = 25.0;
  DpdThermostat fused(PairTable<DpdThermostatParams>(1, with_a));
  const ForceTally tf = fused_two.evaluator.compute(fused_two.system, {true, true}, fused);
  DpdThermostat thermostat = make_thermostat();
  PairInteraction<DpdConservative> conservative(
      PairTable<DpdConservative::Params>(1, DpdConservative::make(25.0, 1.0)));
  Interaction* const both[] = {&conservative, &thermostat};
  const ForceTally ts = split_two.evaluator.compute(split_two.system, {true, true}, both);
  const ParticleData& pf = fused_two.system.particles;
  const ParticleData& ps = split_two.system.particles;
  const double scale = norm(ps.f[0]);
  EXPECT_GT(scale, 1.0);
  EXPECT_EQ(pf.f[0], -pf.f[1]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pf.f[0][k], ps.f[0][k], 1e-12 * scale);
  EXPECT_NEAR(tf.energy, ts.energy, 1e-12);
  EXPECT_GT(tf.energy, 0.1);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(tf.virial(a, b), ts.virial(a, b), 1e-12 * scale);
  // Disabled (Shardlow): F^C alone, as DpdConservative gives it.
  fused.set_enabled(false);
  const ForceTally t_off = fused_two.evaluator.compute(fused_two.system, {true, false}, fused);
  const Vec3 d = pf.x[0] - pf.x[1];
  const double r = norm(d);
  const Vec3 want = d * (25.0 * (1.0 - r) / r);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pf.f[0][k], want[k], 1e-12 * norm(want));
  EXPECT_NEAR(t_off.energy, 12.5 * (1 - r) * (1 - r), 1e-12);
  // gamma = 0 with a != 0 still has the cut-off r_c.
  DpdThermostatParams only_a{0.0, kKT, 1.2, 1.0};
  only_a.a = 10.0;
  EXPECT_EQ(DpdThermostat(PairTable<DpdThermostatParams>(1, only_a)).cutoff(0, 0), 1.2);
}

TEST(DpdThermostat, PerSpeciesPairParameters) {
  PairTable<DpdThermostatParams> table(2, {kGamma, kKT, 1.0, 1.0});
  table.set(0, 1, {0.0, kKT, 1.0, 1.0});  // no thermostat between species 0 and 1
  table.set(1, 1, {2.0, 1.5, 0.8, 1.0});
  DpdThermostat dpd(table);
  EXPECT_EQ(dpd.cutoff(0, 1), 0.0);
  EXPECT_EQ(dpd.cutoff(1, 1), 0.8);
  TwoParticles two({1.0, 1.0, 1.0}, {1.3, 1.2, 1.1}, {0.3, 0.0, 0.0}, {0.0, 0.0, 0.0});
  two.system.species.add({"B", 1.0, 0.5});
  ParticleData& p = two.system.particles;
  p.species[1] = 1;
  for (std::size_t g = 0; g < p.n_ghost(); ++g)
    p.species[p.n_local() + g] = p.species[p.ghost_source[g]];
  two.forces(dpd);
  EXPECT_EQ(p.f[0], Vec3{});  // gamma_01 = 0
  p.species[0] = 1;
  for (std::size_t g = 0; g < p.n_ghost(); ++g)
    p.species[p.n_local() + g] = p.species[p.ghost_source[g]];
  two.forces(dpd);
  const Vec3 d = p.x[0] - p.x[1];
  const double r = norm(d);
  const double w = 1.0 - r / 0.8;
  const double theta = DpdThermostat::pair_random(12345, 77, 7, 3);
  const Vec3 e = d / r;
  const Vec3 want = e * (-2.0 * w * w * dot(e, p.v[0] - p.v[1]) +
                         std::sqrt(2 * 2.0 * 1.5) * w * theta / std::sqrt(0.04));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.f[0][k], want[k], 1e-12 * norm(want));
}

TEST(DpdThermostat, PairRandomIsSymmetricZeroMeanUnitVarianceAndUncorrelated) {
  // Symmetric in the tags; depends on seed, step and both tags.
  EXPECT_EQ(DpdThermostat::pair_random(9, 4, 10, 2000), DpdThermostat::pair_random(9, 4, 2000, 10));
  EXPECT_NE(DpdThermostat::pair_random(9, 4, 10, 2000), DpdThermostat::pair_random(8, 4, 10, 2000));
  EXPECT_NE(DpdThermostat::pair_random(9, 4, 10, 2000), DpdThermostat::pair_random(9, 5, 10, 2000));
  EXPECT_NE(DpdThermostat::pair_random(9, 4, 10, 2000), DpdThermostat::pair_random(9, 4, 11, 2000));
  EXPECT_NE(DpdThermostat::pair_random(9, 4, 10, 2000), DpdThermostat::pair_random(9, 4, 10, 2001));
  // 10^6 pairs (1000 tag pairs x 1000 steps): mean 0 (SE 1e-3), <theta^2> = 1 (SE
  // sqrt(0.8) 1e-3 for the uniform law), <theta^4> = 9/5 (uniform, not Gaussian's 3), bounded by
  // sqrt 3, and no correlation between consecutive steps of one pair (SE 1e-3).
  const int n_pairs = 1000, n_steps = 1000;
  double sum = 0, sum2 = 0, sum4 = 0, lag1 = 0, largest = 0;
  for (int k = 0; k < n_pairs; ++k) {
    const std::int64_t a = 3 * k + 1, b = 7 * k + 5;
    double previous = 0;
    for (int s = 0; s < n_steps; ++s) {
      const double t = DpdThermostat::pair_random(2024, static_cast<std::uint64_t>(s), a, b);
      sum += t;
      sum2 += t * t;
      sum4 += t * t * t * t;
      if (s > 0) lag1 += t * previous;
      previous = t;
      largest = std::max(largest, std::abs(t));
    }
  }
  const double n = static_cast<double>(n_pairs) * n_steps;
  EXPECT_NEAR(sum / n, 0.0, 5e-3);
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(0.8 / n));
  EXPECT_NEAR(sum4 / n, 1.8, 0.02);
  EXPECT_NEAR(lag1 / (n - n_pairs), 0.0, 5e-3);
  EXPECT_LT(largest, std::sqrt(3.0));
  EXPECT_GT(largest, 1.73);
}

TEST(DpdThermostat, RejectsBadParameters) {
  auto make = [](DpdThermostatParams p) {
    return DpdThermostat(PairTable<DpdThermostatParams>(1, p));
  };
  EXPECT_THROW(make({-1.0, 1.0, 1.0, 1.0}), Error);
  EXPECT_THROW(make({4.5, -0.1, 1.0, 1.0}), Error);
  EXPECT_THROW(make({4.5, 1.0, 0.0, 1.0}), Error);
  EXPECT_THROW(make({4.5, 1.0, -1.0, 1.0}), Error);
  EXPECT_THROW(make({4.5, 1.0, 1.0, -0.5}), Error);
  EXPECT_THROW(make({NAN, 1.0, 1.0, 1.0}), Error);
  EXPECT_THROW(DpdThermostat(PairTable<DpdThermostatParams>()), Error);
  EXPECT_NO_THROW(make({0.0, 0.0, 1.0, 0.5}));
  try {
    make({-2.0, 1.0, 1.0, 1.0});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
  }
}

}  // namespace
