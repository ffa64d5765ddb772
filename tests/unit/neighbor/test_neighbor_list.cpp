// The neighbour list against the O(N^2) oracle on random polydisperse systems, periodic and
// bounded, half and full storage; plus the rebuild trigger and the ghost layer.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "mesopart/comm/serial_comm.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/neighbor/all_pairs.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"

using namespace mesopart;

namespace {

ParticleData random_particles(const Box& box, std::size_t n, std::uint64_t seed, int n_species) {
  ParticleData p;
  CounterRng rng(seed, StreamId::random_insertion, 0);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = box.lo()[d] + box.length(d) * rng.uniform();
    const double radius = 0.2 + 0.4 * rng.uniform();  // polydisperse 0.2 .. 0.6
    p.add(x, {}, 1.0, radius, static_cast<int>(i % n_species), static_cast<std::int64_t>(i));
  }
  return p;
}

using PairCount = std::map<std::pair<std::int64_t, std::int64_t>, int>;

PairCount listed_pairs(const ParticleData& p, const NeighborList& list) {
  PairCount count;
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (const std::uint32_t j : list.neighbors(i))
      ++count[{std::min(p.tag[i], p.tag[j]), std::max(p.tag[i], p.tag[j])}];
  return count;
}

/// Every pair the O(N^2) oracle finds within cut-off + skin is listed exactly once (half) or
/// twice (full), and nothing else is.
void expect_same_pairs_as_oracle(const ParticleData& p, const Box& box, const NeighborList& list,
                                 NeighborStorage storage) {
  const auto expected = all_pairs(p, box, [&](std::size_t i, std::size_t j) {
    return list.pair_cutoff(p, i, j) + list.skin();
  });
  ASSERT_GT(expected.size(), 1000u);
  const PairCount got = listed_pairs(p, list);
  const int multiplicity = storage == NeighborStorage::full ? 2 : 1;
  EXPECT_EQ(got.size(), expected.size());
  for (const auto& pr : expected) {
    auto it = got.find(pr);
    ASSERT_NE(it, got.end()) << "missing pair " << pr.first << "-" << pr.second;
    EXPECT_EQ(it->second, multiplicity) << "pair " << pr.first << "-" << pr.second;
  }
}

struct Case {
  std::array<bool, 3> periodic;
  NeighborStorage storage;
  bool radius_rule;
};

class NeighborListVsAllPairs : public ::testing::TestWithParam<Case> {};

TEST_P(NeighborListVsAllPairs, SamePairs) {
  const Case c = GetParam();
  const Box box({-1.0, 0.0, 0.0}, {9.0, 8.0, 11.0}, c.periodic);
  ParticleData p = random_particles(box, 1500, 11, 2);
  NeighborList list(0.25, c.storage);
  PairTable<double> cut(2, 0.0);
  cut.set(0, 0, 1.0);
  cut.set(0, 1, 0.7);
  cut.set(1, 1, 1.3);
  list.set_species_cutoffs(cut);
  if (c.radius_rule) list.set_radius_factor(1.0);
  SerialComm comm;
  comm.build(p, box, list.ghost_width(p));
  list.build(p, box);

  expect_same_pairs_as_oracle(p, box, list, c.storage);
}

INSTANTIATE_TEST_SUITE_P(
    Storages, NeighborListVsAllPairs,
    ::testing::Values(Case{{true, true, true}, NeighborStorage::full, false},
                      Case{{true, true, true}, NeighborStorage::half, false},
                      Case{{true, false, true}, NeighborStorage::full, true},
                      Case{{false, false, false}, NeighborStorage::half, true},
                      Case{{true, true, false}, NeighborStorage::half, false},
                      Case{{true, true, true}, NeighborStorage::full, true}));

// The half rule decides a local-ghost pair by the cell offset, which is exact only because
// ghosts are binned whole boxes of cells from their sources: box lengths that are no
// multiple of the cell edge, several cell subdivisions and mixed axes must all list every
// pair exactly once (and the full list twice).
struct SubdivisionCase {
  int subdivision;
  NeighborStorage storage;
  std::array<bool, 3> periodic;
};

class NeighborListSubdivision : public ::testing::TestWithParam<SubdivisionCase> {};

TEST_P(NeighborListSubdivision, EveryPairOnceWhateverTheGrid) {
  const SubdivisionCase c = GetParam();
  const Box box({0.3, -2.0, 1.0}, {7.67, 4.91, 9.53}, c.periodic);
  ParticleData p = random_particles(box, 1200, 23, 2);
  NeighborList list(0.37, c.storage);
  list.set_cell_subdivision(c.subdivision);
  PairTable<double> cut(2, 0.0);
  cut.set(0, 0, 1.1);
  cut.set(0, 1, 0.9);
  cut.set(1, 1, 1.2);
  list.set_species_cutoffs(cut);
  SerialComm comm;
  comm.build(p, box, list.ghost_width(p));
  list.build(p, box);
  expect_same_pairs_as_oracle(p, box, list, c.storage);
}

INSTANTIATE_TEST_SUITE_P(
    Grids, NeighborListSubdivision,
    ::testing::Values(SubdivisionCase{1, NeighborStorage::half, {true, true, true}},
                      SubdivisionCase{2, NeighborStorage::half, {true, true, true}},
                      SubdivisionCase{3, NeighborStorage::half, {true, true, true}},
                      SubdivisionCase{4, NeighborStorage::half, {true, false, true}},
                      SubdivisionCase{3, NeighborStorage::full, {true, true, false}},
                      SubdivisionCase{1, NeighborStorage::full, {false, true, true}}));

TEST(NeighborList, RebuildTriggerAtHalfSkin) {
  const Box box = Box::cube(10.0);
  ParticleData p = random_particles(box, 200, 3, 1);
  NeighborList list(0.4, NeighborStorage::full);
  list.set_species_cutoffs(PairTable<double>(1, 1.0));
  EXPECT_TRUE(list.needs_rebuild(p, box));  // never built
  SerialComm comm;
  comm.build(p, box, list.ghost_width(p));
  list.build(p, box);
  EXPECT_FALSE(list.needs_rebuild(p, box));
  p.x[17].x += 0.19;
  EXPECT_FALSE(list.needs_rebuild(p, box));
  p.x[17].x += 0.02;  // now 0.21 > skin/2
  EXPECT_TRUE(list.needs_rebuild(p, box));
  p.x[17].x = std::nan("");
  EXPECT_TRUE(list.needs_rebuild(p, box));
}

TEST(NeighborList, BoxChangeCountsTowardsSkin) {
  Box box = Box::cube(10.0);
  ParticleData p = random_particles(box, 200, 4, 1);
  NeighborList list(0.4, NeighborStorage::full);
  list.set_species_cutoffs(PairTable<double>(1, 1.0));
  SerialComm comm;
  comm.build(p, box, list.ghost_width(p));
  list.build(p, box);
  box.set_lengths({10.3, 10.0, 10.0});
  EXPECT_TRUE(list.needs_rebuild(p, box));
}

TEST(SerialComm, GhostsAreImagesAndFollowTheBox) {
  Box box = Box::cube(6.0);
  ParticleData p = random_particles(box, 300, 5, 1);
  SerialComm comm;
  comm.build(p, box, 1.5);
  ASSERT_GT(p.n_ghost(), 0u);
  // Every particle within 1.5 of a face (per axis) has an image; check a corner particle has 7.
  p.clear_ghosts();
  p.x[0] = {0.1, 0.1, 0.1};
  comm.build(p, box, 1.5);
  int images_of_0 = 0;
  for (std::size_t g = 0; g < p.n_ghost(); ++g)
    if (p.ghost_source[g] == 0) ++images_of_0;
  EXPECT_EQ(images_of_0, 7);
  // Ghost positions follow a change of box length.
  box.set_bounds({0, 0, 0}, {7.0, 6.0, 6.0});
  comm.update_ghosts(p, box);
  for (std::size_t g = 0; g < p.n_ghost(); ++g) {
    const auto s = p.ghost_source[g];
    const auto& sh = p.ghost_shift[g];
    EXPECT_DOUBLE_EQ(p.x[p.n_local() + g].x, p.x[s].x + sh[0] * 7.0);
  }
}

TEST(SerialComm, GhostsGoIntoArraysReservedForExactlyThem) {
  // After a spatial sort the arrays hold exactly the locals; the ghosts are counted first and
  // reserved, so adding them does not double the arrays (1.7x LAMMPS's memory at 10^6 soft
  // spheres before, docs/performance.md). Also with a box shorter than twice the width (a
  // particle near both faces of an axis has two images along it).
  for (const double width : {1.5, 3.5}) {
    SCOPED_TRACE(width);
    const Box box = Box::cube(6.0);
    ParticleData p = random_particles(box, 500, 8, 1);
    std::vector<std::uint32_t> reversed(p.n_local());
    for (std::size_t k = 0; k < reversed.size(); ++k)
      reversed[k] = static_cast<std::uint32_t>(reversed.size() - 1 - k);
    p.permute_local(reversed);
    ASSERT_EQ(p.x.capacity(), p.n_local());
    SerialComm comm;
    comm.build(p, box, width);
    ASSERT_GT(p.n_ghost(), 0u);
    EXPECT_EQ(p.x.capacity(), p.n_total());
    EXPECT_EQ(p.body.capacity(), p.n_total());
    EXPECT_EQ(p.ghost_shift.capacity(), p.n_ghost());
  }
}

TEST(SerialComm, FoldForcesAddsGhostForceToSource) {
  const Box box = Box::cube(6.0);
  ParticleData p = random_particles(box, 100, 6, 1);
  SerialComm comm;
  comm.build(p, box, 1.5);
  ASSERT_GT(p.n_ghost(), 0u);
  const std::size_t g = p.n_local();
  const auto s = p.ghost_source[0];
  p.f[g] = {1.0, 2.0, 3.0};
  comm.fold_forces(p);
  EXPECT_DOUBLE_EQ(p.f[s].y, 2.0);
  EXPECT_DOUBLE_EQ(p.f[g].y, 0.0);
}

TEST(SerialComm, RejectsBoxShorterThanGhostWidth) {
  const Box box = Box::cube(1.0);
  ParticleData p = random_particles(box, 10, 7, 1);
  SerialComm comm;
  EXPECT_THROW(comm.build(p, box, 1.5), Error);
}

}  // namespace
