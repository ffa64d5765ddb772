#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/kinetic.hpp"
#include "mesopart/particles/velocities.hpp"

using namespace mesopart;

namespace {

ParticleData mixed_masses(std::size_t n) {
  ParticleData p;
  for (std::size_t i = 0; i < n; ++i)
    p.add({double(i), 0, 0}, {}, i % 3 == 0 ? 4.0 : 1.0, 0.5, 0, static_cast<std::int64_t>(i));
  return p;
}

}  // namespace

TEST(Velocities, ZeroMomentumAndExactTemperature) {
  ParticleData p = mixed_masses(10000);
  assign_maxwell_boltzmann(p, 1.7, 42, 3);
  const Vec3 mom = total_momentum(p);
  EXPECT_LT(norm(mom), 1e-10);
  EXPECT_NEAR(temperature(p, 3), 1.7, 1.7e-12);
  // Equipartition per species: heavy particles have the same mean 0.5 m v^2 per component.
  double ke_heavy = 0, ke_light = 0;
  std::size_t n_heavy = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const double ke = 0.5 * p.mass[i] * norm2(p.v[i]);
    (p.mass[i] > 2.0 ? ke_heavy : ke_light) += ke;
    n_heavy += p.mass[i] > 2.0;
  }
  EXPECT_NEAR(ke_heavy / n_heavy / 1.5, 1.7, 0.1);
  EXPECT_NEAR(ke_light / (p.n_local() - n_heavy) / 1.5, 1.7, 0.1);
}

TEST(Velocities, IndependentOfArrayOrder) {
  ParticleData a = mixed_masses(3000);
  ParticleData b = mixed_masses(3000);
  std::vector<std::uint32_t> order(3000);
  std::iota(order.begin(), order.end(), 0u);
  CounterRng rng(1, StreamId::lattice_jitter, 0);
  for (std::size_t k = order.size() - 1; k > 0; --k)
    std::swap(order[k], order[rng.next_u64() % (k + 1)]);
  b.permute_local(order);
  assign_maxwell_boltzmann(a, 1.0, 7, 3);
  assign_maxwell_boltzmann(b, 1.0, 7, 3);
  for (std::size_t k = 0; k < 3000; ++k) {
    ASSERT_EQ(b.tag[k], a.tag[order[k]]);
    EXPECT_EQ(b.v[k], a.v[order[k]]);  // bit for bit
  }
}

TEST(Velocities, SeedChangesTheDraw) {
  ParticleData a = mixed_masses(100), b = mixed_masses(100);
  assign_maxwell_boltzmann(a, 1.0, 1, 3);
  assign_maxwell_boltzmann(b, 1.0, 2, 3);
  EXPECT_NE(a.v, b.v);
  EXPECT_NEAR(temperature(b, 3), 1.0, 1e-12);
}

TEST(Velocities, ZeroTemperatureAndErrors) {
  ParticleData p = mixed_masses(10);
  assign_maxwell_boltzmann(p, 0.0, 1, 3);
  for (const Vec3& v : p.v) EXPECT_EQ(v, Vec3{});
  EXPECT_THROW(assign_maxwell_boltzmann(p, -1.0, 1, 3), Error);
  ParticleData one = mixed_masses(1);
  EXPECT_THROW(assign_maxwell_boltzmann(one, 1.0, 1, 3), Error);
  ParticleData massless;
  massless.add({}, {}, 0.0, 0.5, 0, 0);
  massless.add({}, {}, 1.0, 0.5, 0, 1);
  EXPECT_THROW(assign_maxwell_boltzmann(massless, 1.0, 1, 3), Error);
}
