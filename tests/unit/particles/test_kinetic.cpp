#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/kinetic.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

// Terms spanning 30 orders of magnitude with both signs: their floating-point sum depends
// strongly on the order in which they are added.
std::vector<double> order_sensitive_terms(std::size_t n) {
  std::vector<double> t(n);
  CounterRng rng(3, StreamId::lattice_jitter, 0);
  for (auto& v : t) v = (rng.uniform() - 0.5) * std::pow(10.0, 30.0 * rng.uniform() - 15.0);
  return t;
}

ParticleData two_particles() {
  ParticleData p;
  p.add({0, 0, 0}, {1.0, 2.0, 0.0}, 2.0, 0.5, 0, 0);
  p.add({1, 0, 0}, {-1.0, 0.0, 3.0}, 1.0, 0.5, 0, 1);
  return p;
}

}  // namespace

TEST(BlockSum, SameBitsForAnyThreadCount) {
  const auto terms = order_sensitive_terms(100003);  // 25 blocks, the last one partial
  auto sum = [&] {
    return block_sum<double>(terms.size(), [&](std::size_t i) { return terms[i]; });
  };
#ifdef MESOPART_HAVE_OPENMP
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const double one = sum();
  omp_set_num_threads(2);
  const double two = sum();
  omp_set_num_threads(3);
  const double three = sum();
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
#else
  const double one = sum();
#endif
  // The definition: blocks of kSumBlock summed in order, then the block sums in order.
  double reference = 0.0;
  for (std::size_t b = 0; b * kSumBlock < terms.size(); ++b) {
    double s = 0.0;
    for (std::size_t i = b * kSumBlock; i < std::min(terms.size(), (b + 1) * kSumBlock); ++i)
      s += terms[i];
    reference += s;
  }
  EXPECT_EQ(one, reference);
  // The test means something only if another order gives other bits.
  double reversed = 0.0;
  for (std::size_t i = terms.size(); i-- > 0;) reversed += terms[i];
  EXPECT_NE(one, reversed);
}

TEST(BlockSum, EmptyAndVectorTerms) {
  EXPECT_EQ(block_sum<double>(0, [](std::size_t) { return 1.0; }), 0.0);
  const Vec3 s = block_sum<Vec3>(10000, [](std::size_t i) { return Vec3{1.0, double(i), -2.0}; });
  EXPECT_EQ(s, (Vec3{10000.0, 49995000.0, -20000.0}));
}

TEST(Kinetic, SumsOfTwoParticles) {
  const ParticleData p = two_particles();
  // KE = 0.5*2*5 + 0.5*1*10 = 10
  EXPECT_DOUBLE_EQ(kinetic_energy(p), 10.0);
  EXPECT_DOUBLE_EQ(total_mass(p), 3.0);
  EXPECT_EQ(total_momentum(p), (Vec3{1.0, 4.0, 3.0}));
  const Vec3 vcm = centre_of_mass_velocity(p);
  EXPECT_DOUBLE_EQ(vcm.y, 4.0 / 3.0);
  const Mat3 k = kinetic_tensor(p);
  EXPECT_DOUBLE_EQ(k(0, 0), 2.0 * 1.0 + 1.0 * 1.0);
  EXPECT_DOUBLE_EQ(k(0, 1), 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(k(1, 0), 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(k(0, 2), -3.0);
  EXPECT_DOUBLE_EQ(k(2, 2), 9.0);
  EXPECT_DOUBLE_EQ(k.trace(), 2.0 * kinetic_energy(p));
  // T = 2 KE / (3N - 3) = 20 / 3
  EXPECT_DOUBLE_EQ(temperature(p, 3), 20.0 / 3.0);
  EXPECT_DOUBLE_EQ(temperature(p, 0), 20.0 / 6.0);
}

TEST(Kinetic, GhostsAreNotCounted) {
  ParticleData p = two_particles();
  p.add_ghost(0, {1, 0, 0}, Box::cube(5.0));
  EXPECT_DOUBLE_EQ(kinetic_energy(p), 10.0);
  EXPECT_DOUBLE_EQ(total_mass(p), 3.0);
}

TEST(Kinetic, TemperatureWithNoFreeDegreeIsZero) {
  ParticleData p;
  p.add({0, 0, 0}, {1, 1, 1}, 1.0, 0.5, 0, 0);
  EXPECT_EQ(translational_dof(p, 3), 0);
  EXPECT_EQ(temperature(p, 3), 0.0);
  EXPECT_EQ(temperature(ParticleData{}, 3), 0.0);
  EXPECT_DOUBLE_EQ(temperature(p, 0), 1.0);
}
