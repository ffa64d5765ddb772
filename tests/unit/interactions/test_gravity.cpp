// Gravity: F = m g on every local, U = -m g . x with the unwrapped position (image counts),
// no virial, bit-identical energy for 1 and 2 threads, and a non-finite g refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/interactions/gravity.hpp"
#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

TEST(Gravity, ForceIsMassTimesG) {
  System sys;
  sys.box = Box({0, 0, 0}, {10, 10, 10});
  sys.particles.add({1, 2, 3}, {}, 2.0, 0.5, 0, 0);
  sys.particles.add({4, 5, 6}, {}, 0.5, 0.5, 0, 1);
  sys.particles.f[1] = {1.0, 0.0, 0.0};  // gravity adds to what is there
  Gravity gravity({0.1, 0.0, -9.81});
  EXPECT_EQ(gravity.name(), "gravity");
  EXPECT_EQ(gravity.cutoff(0, 0), 0.0);
  ForceTally tally;
  gravity.compute(sys, NeighborList{}, {}, tally);
  EXPECT_DOUBLE_EQ(sys.particles.f[0].x, 0.2);
  EXPECT_DOUBLE_EQ(sys.particles.f[0].z, -19.62);
  EXPECT_DOUBLE_EQ(sys.particles.f[1].x, 1.05);
  EXPECT_DOUBLE_EQ(sys.particles.f[1].z, -4.905);
  EXPECT_EQ(tally.energy, 0.0);  // not asked for
  EXPECT_EQ(tally.virial, Mat3{});
}

TEST(Gravity, EnergyUsesUnwrappedHeight) {
  System sys;
  sys.box = Box({0, 0, -5}, {10, 10, 5});  // periodic in z, length 10
  sys.particles.add({1, 2, 3}, {}, 2.0, 0.5, 0, 0);
  sys.particles.add({4, 5, -1}, {}, 0.5, 0.5, 0, 1);
  sys.particles.image[0] = {0, 0, 2};   // really at z = 23
  sys.particles.image[1] = {1, 0, -1};  // really at z = -11
  const double g = 9.81;
  Gravity gravity({0, 0, -g});
  ForceTally tally;
  tally.energy = 1.0;  // the energy is added to the tally
  gravity.compute(sys, NeighborList{}, {true, true}, tally);
  EXPECT_NEAR(tally.energy, 1.0 + 2.0 * g * 23.0 + 0.5 * g * (-11.0), 1e-12);
  EXPECT_EQ(tally.virial, Mat3{});
  // Lifting a particle by h costs m g h.
  sys.particles.x[1].z += 0.25;
  ForceTally lifted;
  gravity.compute(sys, NeighborList{}, {true, false}, lifted);
  EXPECT_NEAR(lifted.energy - (tally.energy - 1.0), 0.5 * g * 0.25, 1e-12);
}

TEST(Gravity, RejectsNonFiniteAcceleration) {
  EXPECT_THROW(Gravity({0, 0, std::numeric_limits<double>::quiet_NaN()}), Error);
  EXPECT_THROW(Gravity({std::numeric_limits<double>::infinity(), 0, 0}), Error);
}

#ifdef MESOPART_HAVE_OPENMP
TEST(Gravity, IdenticalForOneAndTwoThreads) {
  System sys;
  sys.box = Box::cube(10.0);
  CounterRng rng(3, StreamId::lattice_jitter, 0);
  for (std::int64_t i = 0; i < 20000; ++i)
    sys.particles.add({10 * rng.uniform(), 10 * rng.uniform(), 10 * rng.uniform()}, {},
                      0.5 + rng.uniform(), 0.5, 0, i);
  Gravity gravity({0.3, -0.2, -9.81});
  double energy[2];
  std::vector<Vec3> f[2];
  const int saved = omp_get_max_threads();
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    sys.particles.zero_forces();
    ForceTally tally;
    gravity.compute(sys, NeighborList{}, {true, false}, tally);
    energy[t] = tally.energy;
    f[t] = sys.particles.f;
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(energy[0], energy[1]);
  EXPECT_EQ(f[0], f[1]);
}
#endif
