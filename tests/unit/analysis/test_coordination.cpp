#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mesopart/analysis/coordination.hpp"
#include "mesopart/core/box.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/particles/lattice.hpp"
#include "mesopart/particles/particle_data.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

ParticleData lattice_particles(LatticeType type, int cells, double a, double radius, Box& box) {
  box = Box::cube(cells * a);
  const std::size_t n = static_cast<std::size_t>(sites_per_cell(type)) *
                        static_cast<std::size_t>(cells) * cells * cells;
  ParticleData p;
  const auto sites = lattice_for_count(type, n, box);
  for (std::size_t i = 0; i < sites.size(); ++i)
    p.add(sites[i], {}, 1.0, radius, 0, static_cast<std::int64_t>(i));
  return p;
}

// The slow, obvious twin: all pairs under the minimum image, then sweeps that drop every
// rattler at once until a sweep drops none.
std::vector<int> reference_z(const ParticleData& p, const Box& box, const CoordinationOptions& o) {
  const std::size_t n = p.n_local();
  auto excluded = [&](std::size_t i) {
    return !o.exclude_partner_species.empty() && o.exclude_partner_species[p.species[i]];
  };
  std::vector<std::vector<std::size_t>> contacts(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || excluded(i) || excluded(j)) continue;
      const double reach = p.radius[i] + p.radius[j] + o.contact_tolerance;
      if (norm(box.min_image(p.x[j] - p.x[i])) < reach) contacts[i].push_back(j);
    }
  std::vector<bool> alive(n, true);
  for (std::size_t i = 0; i < n; ++i) alive[i] = !excluded(i);
  auto z_of = [&](std::size_t i) {
    int z = o.extra_contacts.empty() ? 0 : o.extra_contacts[i];
    for (const std::size_t j : contacts[i]) z += alive[j] ? 1 : 0;
    return z;
  };
  if (o.remove_rattlers) {
    for (bool changed = true; changed;) {
      changed = false;
      std::vector<bool> next = alive;
      for (std::size_t i = 0; i < n; ++i)
        if (alive[i] && z_of(i) < o.rattler_threshold) {
          next[i] = false;
          changed = true;
        }
      alive = next;
    }
  }
  std::vector<int> z(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (!alive[i]) continue;
    if (!o.count_species.empty() && !o.count_species[p.species[i]]) continue;
    if (o.region) {
      Vec3 x = p.x[i];
      Image ignored{0, 0, 0};
      box.wrap(x, ignored);
      bool inside = true;
      for (int d = 0; d < 3; ++d)
        inside = inside && x[d] >= o.region->first[d] && x[d] < o.region->second[d];
      if (!inside) continue;
    }
    z[i] = z_of(i);
  }
  return z;
}

// Random polydisperse spheres in a periodic box, dense enough for a mix of 0 to ~8 contacts.
ParticleData random_spheres(std::size_t n, const Box& box, std::uint64_t seed) {
  CounterRng rng(seed, StreamId::random_insertion, 0);
  ParticleData p;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = box.lo()[d] + box.length(d) * rng.uniform();
    p.add(x, {}, 1.0, 0.4 + 0.2 * rng.uniform(), static_cast<int>(i % 3),
          static_cast<std::int64_t>(i));
  }
  return p;
}

// A triangle A, B, C of touching unit spheres with a chain hanging off C (C-D, D-E, ...).
ParticleData triangle_with_chain(int chain_length) {
  ParticleData p;
  const double h = std::sqrt(3.0) / 2.0;
  p.add({0.0, 0.0, 0.0}, {}, 1.0, 0.5, 0, 0);
  p.add({1.0, 0.0, 0.0}, {}, 1.0, 0.5, 0, 1);
  p.add({0.5, h, 0.0}, {}, 1.0, 0.5, 0, 2);
  for (int k = 1; k <= chain_length; ++k) p.add({0.5, h + k, 0.0}, {}, 1.0, 0.5, 0, 2 + k);
  return p;
}

const Box kOpenBox({-10, -10, -10}, {10, 10, 10}, {false, false, false});

}  // namespace

TEST(Coordination, FccTouchingHasTwelve) {
  Box box;
  const ParticleData p =
      lattice_particles(LatticeType::fcc, 4, 1.0, 0.5 / std::numbers::sqrt2, box);
  CoordinationOptions opt;
  opt.contact_tolerance = 1e-9;
  const auto result = coordination(p, box, opt);
  EXPECT_EQ(result.counted, p.n_local());
  EXPECT_EQ(result.mean, 12.0);
  EXPECT_EQ(result.contacts, 12 * p.n_local());
  ASSERT_EQ(result.histogram.size(), 13u);
  EXPECT_EQ(result.histogram[12], p.n_local());
  for (const int z : result.z) EXPECT_EQ(z, 12);
  // Slightly apart: no contacts at all.
  const ParticleData apart =
      lattice_particles(LatticeType::fcc, 4, 1.0, 0.5 / std::numbers::sqrt2 - 1e-6, box);
  EXPECT_EQ(coordination(apart, box, opt).mean, 0.0);
  // Rattler removal keeps a lattice of 12s whole.
  opt.remove_rattlers = true;
  EXPECT_EQ(coordination(p, box, opt).rattlers, 0u);
}

TEST(Coordination, SimpleCubicHasSix) {
  Box box;
  const ParticleData p = lattice_particles(LatticeType::sc, 4, 1.0, 0.5, box);
  CoordinationOptions opt;
  opt.contact_tolerance = 1e-9;
  const auto result = coordination(p, box, opt);
  EXPECT_EQ(result.mean, 6.0);
  ASSERT_EQ(result.histogram.size(), 7u);
  EXPECT_EQ(result.histogram[6], p.n_local());
}

// E dangles off D, D off C: with threshold 2, E goes, then D (down to one contact), and C is
// left with its two triangle contacts. Removal is iterative: one sweep would leave D.
TEST(Coordination, DanglingChainIsRemovedAsRattlers) {
  const ParticleData p = triangle_with_chain(2);
  CoordinationOptions opt;
  opt.contact_tolerance = 1e-9;
  opt.rattler_threshold = 2;
  const auto kept = coordination(p, kOpenBox, opt);
  EXPECT_EQ(kept.counted, 5u);
  EXPECT_EQ(kept.z, (std::vector<int>{2, 2, 3, 2, 1}));
  EXPECT_EQ(kept.histogram, (std::vector<std::size_t>{0, 1, 3, 1}));
  EXPECT_DOUBLE_EQ(kept.mean, 2.0);
  opt.remove_rattlers = true;
  const auto peeled = coordination(p, kOpenBox, opt);
  EXPECT_EQ(peeled.rattlers, 2u);
  EXPECT_EQ(peeled.counted, 3u);
  EXPECT_EQ(peeled.z, (std::vector<int>{2, 2, 2, -1, -1}));
  EXPECT_EQ(peeled.contacts, 6u);
  EXPECT_EQ(peeled.histogram, (std::vector<std::size_t>{0, 0, 3}));
  // One dangling sphere: it goes, and its partner's count drops from 3 to 2.
  const auto single = coordination(triangle_with_chain(1), kOpenBox, opt);
  EXPECT_EQ(single.rattlers, 1u);
  EXPECT_EQ(single.z, (std::vector<int>{2, 2, 2, -1}));
  // A wall contact passed in holds the end of the chain, so nothing is removed.
  opt.extra_contacts = {0, 0, 0, 0, 1};
  const auto held = coordination(p, kOpenBox, opt);
  EXPECT_EQ(held.rattlers, 0u);
  EXPECT_EQ(held.z, (std::vector<int>{2, 2, 3, 2, 2}));
  // With the default threshold (4) the whole cluster is rattlers.
  CoordinationOptions strict;
  strict.contact_tolerance = 1e-9;
  strict.remove_rattlers = true;
  const auto none = coordination(p, kOpenBox, strict);
  EXPECT_EQ(none.rattlers, 5u);
  EXPECT_EQ(none.counted, 0u);
  EXPECT_EQ(none.mean, 0.0);
}

// A grain layer (species 0) resting on a substrate layer (species 1), both square lattices,
// periodic in x and y: 4 in-plane contacts plus 1 with the substrate, or 4 when the substrate
// is excluded.
TEST(Coordination, ExcludedSubstrateContactsAreNotCounted) {
  const Box box({0, 0, 0}, {4, 4, 10}, {true, true, false});
  ParticleData p;
  std::int64_t tag = 0;
  for (int layer = 0; layer < 2; ++layer)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 4; ++ix)
        p.add({ix + 0.5, iy + 0.5, layer + 0.5}, {}, 1.0, 0.5, layer == 0 ? 1 : 0, tag++);
  CoordinationOptions grains;
  grains.count_species = {true, false};
  // The spacing is exact in binary: touching (|r_ij| == r_i + r_j) is not a contact unless the
  // tolerance admits it.
  EXPECT_EQ(coordination(p, box, grains).mean, 0.0);
  grains.contact_tolerance = 1e-9;
  const auto with_substrate = coordination(p, box, grains);
  EXPECT_EQ(with_substrate.counted, 16u);
  EXPECT_EQ(with_substrate.mean, 5.0);
  CoordinationOptions excluded = grains;
  excluded.exclude_partner_species = {false, true};
  const auto without = coordination(p, box, excluded);
  EXPECT_EQ(without.counted, 16u);
  EXPECT_EQ(without.mean, 4.0);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_EQ(without.z[i], -1);  // substrate not measured
  // Excluding the substrate without a species filter measures the grains only.
  excluded.count_species.clear();
  EXPECT_EQ(coordination(p, box, excluded).counted, 16u);
  // Rattler test with threshold 5: the substrate contact decides.
  grains.remove_rattlers = excluded.remove_rattlers = true;
  grains.rattler_threshold = excluded.rattler_threshold = 5;
  EXPECT_EQ(coordination(p, box, grains).rattlers, 0u);
  EXPECT_EQ(coordination(p, box, excluded).rattlers, 16u);
  CoordinationOptions bad;
  bad.exclude_partner_species = {true};
  EXPECT_THROW(coordination(p, box, bad), Error);
}

// Only centres in the region are measured, but their contacts across its edge all count.
TEST(Coordination, RegionMeasuresCentresInsideWithAllTheirContacts) {
  Box box;
  const ParticleData p =
      lattice_particles(LatticeType::fcc, 4, 1.0, 0.5 / std::numbers::sqrt2, box);
  CoordinationOptions opt;
  opt.contact_tolerance = 1e-9;
  opt.region = {{0.0, 0.0, 0.0}, {4.0, 4.0, 2.0}};
  const auto result = coordination(p, box, opt);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) inside += p.x[i].z < 2.0 ? 1 : 0;
  EXPECT_EQ(inside, p.n_local() / 2);
  EXPECT_EQ(result.counted, inside);
  EXPECT_EQ(result.mean, 12.0);
  for (std::size_t i = 0; i < p.n_local(); ++i) EXPECT_EQ(result.z[i], p.x[i].z < 2.0 ? 12 : -1);
}

// The cell-grid result equals the all-pairs reference, particle by particle, on random
// polydisperse spheres with every option in play.
TEST(Coordination, MatchesAllPairsReference) {
  const Box box({0, 0, 0}, {9, 8, 7}, {true, true, false});
  const ParticleData p = random_spheres(600, box, 3);
  std::vector<CoordinationOptions> cases(5);
  cases[1].remove_rattlers = true;
  cases[2].remove_rattlers = true;
  cases[2].rattler_threshold = 2;
  cases[3].exclude_partner_species = {false, false, true};
  cases[3].count_species = {true, false, true};
  cases[3].remove_rattlers = true;
  cases[3].rattler_threshold = 3;
  cases[4].region = {{1.0, 2.0, 1.5}, {6.0, 7.5, 5.0}};
  cases[4].contact_tolerance = 0.05;
  cases[4].remove_rattlers = true;
  cases[4].rattler_threshold = 3;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto result = coordination(p, box, cases[k]);
    const auto expected = reference_z(p, box, cases[k]);
    EXPECT_EQ(result.z, expected) << "case " << k;
    std::size_t counted = 0, contacts = 0;
    for (const int z : expected)
      if (z >= 0) {
        ++counted;
        contacts += static_cast<std::size_t>(z);
      }
    EXPECT_EQ(result.counted, counted) << "case " << k;
    EXPECT_EQ(result.contacts, contacts) << "case " << k;
    EXPECT_GT(result.mean, 0.5) << "case " << k;
  }
}

TEST(Coordination, RefusesContactsLongerThanHalfTheBox) {
  Box box;
  const ParticleData p = lattice_particles(LatticeType::sc, 2, 1.0, 0.5, box);
  CoordinationOptions opt;
  opt.contact_tolerance = 1e-9;
  EXPECT_THROW(coordination(p, box, opt), Error);
}

TEST(Coordination, SameResultForAnyThreadCount) {
  const Box box = Box::cube(15.0);
  const ParticleData p = random_spheres(6000, box, 8);
  CoordinationOptions opt;
  opt.remove_rattlers = true;
#ifdef MESOPART_HAVE_OPENMP
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = coordination(p, box, opt);
  omp_set_num_threads(2);
  const auto two = coordination(p, box, opt);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.z, two.z);
  EXPECT_EQ(one.histogram, two.histogram);
  EXPECT_EQ(one.mean, two.mean);
#else
  const auto one = coordination(p, box, opt);
#endif
  EXPECT_GT(one.counted, 0u);
  EXPECT_GT(one.rattlers, 0u);
}
