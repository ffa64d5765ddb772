// ContactHistory: tangential history per neighbour-list entry, carried by tag pair across list
// rebuilds after a spatial reordering (orientation flips included), across periodic ghosts,
// and across save_state/load_state into a fresh object; canonical records; both rows of a
// full list keep their own values; zero and -0.0 handling; corrupt state refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <tuple>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/interactions/granular/contact_history.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

// Random spheres in a periodic cube with ghosts and a contact list (radius factor 1, no
// species cut-off), built as Simulation builds them. Tags are not the indices.
struct Cloud {
  System system;
  ForceEvaluator evaluator;

  explicit Cloud(NeighborStorage storage, std::int64_t tag_stride = 7, std::size_t n = 120,
                 double side = 5.0) {
    system.box = Box::cube(side);
    system.species.add({"grain", 1.0, 0.5});
    CounterRng rng(21, StreamId::lattice_jitter, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3 x{rng.uniform() * side, rng.uniform() * side, rng.uniform() * side};
      system.particles.add(x, {}, 1.0, 0.4 + 0.2 * rng.uniform(), 0,
                           1000 + tag_stride * static_cast<std::int64_t>(k));
    }
    evaluator = ForceEvaluator(NeighborList(0.2, storage));
    evaluator.list().set_species_cutoffs(PairTable<double>(1, 0.0));
    evaluator.list().set_radius_factor(1.0);
    build();
  }
  const NeighborList& list() const { return evaluator.list(); }
  void build() { evaluator.rebuild(system); }
  /// Reorders the locals (as a spatial sort does) and rebuilds ghosts and list.
  void permute(const std::vector<std::uint32_t>& order) {
    system.particles.clear_ghosts();
    system.particles.permute_local(order);
    build();
  }
  std::vector<std::uint32_t> reversed_order() const {
    std::vector<std::uint32_t> order(system.particles.n_local());
    std::iota(order.rbegin(), order.rend(), 0u);
    return order;
  }
};

// A value for the history of the contact of tag a with tag b, antisymmetric in the tags
// (what a half list would hold for either orientation).
Vec3 pair_value(std::int64_t a, std::int64_t b) {
  const std::int64_t lo = std::min(a, b), hi = std::max(a, b);
  const Vec3 canonical{1e-3 * static_cast<double>(lo), -1e-4 * static_cast<double>(hi),
                       std::sin(static_cast<double>(lo * 31 + hi))};
  return a < b ? canonical : -canonical;
}

// Entry tags of the current list.
std::vector<std::pair<std::int64_t, std::int64_t>> entry_tags(const Cloud& c) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  const ParticleData& p = c.system.particles;
  for (std::size_t i = 0; i < c.list().rows(); ++i)
    for (const std::uint32_t j : c.list().neighbors(i)) out.emplace_back(p.tag[i], p.tag[j]);
  return out;
}

void fill_with_pair_values(ContactHistory& h, const Cloud& c) {
  const auto tags = entry_tags(c);
  ASSERT_EQ(tags.size(), h.size());
  for (std::size_t k = 0; k < tags.size(); ++k) h[k] = pair_value(tags[k].first, tags[k].second);
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}

}  // namespace

TEST(ContactHistory, KeepsValuesByTagPairAcrossReorderAndRebuild) {
  // Tags 7 apart (looked up in a dense table) and 10^12 apart (a sorted one).
  for (const std::int64_t stride : {std::int64_t{7}, std::int64_t{1'000'000'000'000}}) {
    SCOPED_TRACE(stride);
    Cloud cloud(NeighborStorage::half, stride);
    ContactHistory h;
    h.sync(cloud.system.particles, cloud.list());
    ASSERT_EQ(h.size(), cloud.list().n_pairs());
    ASSERT_GT(h.size(), 50u);
    EXPECT_EQ(h.n_active(), 0u);  // a fresh history is zero
    fill_with_pair_values(h, cloud);
    const auto before = entry_tags(cloud);

    // A sync without a rebuild keeps the values as they are.
    h.sync(cloud.system.particles, cloud.list());
    EXPECT_EQ(h[3], pair_value(before[3].first, before[3].second));

    cloud.permute(cloud.reversed_order());
    h.sync(cloud.system.particles, cloud.list());
    const auto after = entry_tags(cloud);
    ASSERT_EQ(h.size(), after.size());
    ASSERT_EQ(after.size(), before.size());  // same pairs, other indices and rows

    // The test means something only if some pairs changed orientation and some sit across
    // the periodic boundary.
    std::map<std::pair<std::int64_t, std::int64_t>, int> orientation;
    for (const auto& t : before) orientation[t] = 1;
    std::size_t flipped = 0;
    for (const auto& t : after) flipped += orientation.count(t) == 0;
    EXPECT_GT(flipped, 10u);
    std::size_t ghost_entries = 0;
    for (std::size_t i = 0; i < cloud.list().rows(); ++i)
      for (const std::uint32_t j : cloud.list().neighbors(i))
        ghost_entries += j >= cloud.system.particles.n_local();
    EXPECT_GT(ghost_entries, 5u);

    for (std::size_t k = 0; k < after.size(); ++k)
      ASSERT_EQ(h[k], pair_value(after[k].first, after[k].second))
          << "entry " << k << " tags " << after[k].first << " " << after[k].second;
    EXPECT_EQ(h.n_active(), h.size());
    EXPECT_EQ(h.find(after[0].first, after[0].second), pair_value(after[0].first, after[0].second));
    EXPECT_EQ(h.find(after[0].second, after[0].first), pair_value(after[0].second, after[0].first));
    EXPECT_EQ(h.find(1, 2), Vec3{});
  }
}

TEST(ContactHistory, RemapAfterRebuildEqualsSaveLoadThenRebuild) {
  // Two routes to the new list: the remap of a rebuild, and a checkpoint loaded into a fresh
  // history then applied to the new list. A resumed run takes the second where the
  // uninterrupted one takes the first: they must agree to the bit, with some values zero,
  // in half and full lists.
  for (const NeighborStorage storage : {NeighborStorage::half, NeighborStorage::full}) {
    Cloud cloud(storage);
    ContactHistory h;
    h.sync(cloud.system.particles, cloud.list());
    const auto tags = entry_tags(cloud);
    for (std::size_t k = 0; k < tags.size(); ++k)
      h[k] = k % 3 == 0 ? Vec3{} : pair_value(tags[k].first, tags[k].second) * (1.0 + 1e-3 * k);
    ByteWriter w;
    h.save_state(w);
    cloud.permute(cloud.reversed_order());
    h.sync(cloud.system.particles, cloud.list());
    ContactHistory resumed;
    ByteReader r(w.bytes());
    resumed.load_state(r);
    resumed.sync(cloud.system.particles, cloud.list());
    EXPECT_TRUE(same_bits(h.values(), resumed.values()));
    EXPECT_GT(h.n_active(), tags.size() / 2);
  }
}

TEST(ContactHistory, NewPairsStartAtZeroAndZeroValuesAreNotKept) {
  Cloud cloud(NeighborStorage::half);
  ContactHistory h;
  h.sync(cloud.system.particles, cloud.list());
  fill_with_pair_values(h, cloud);
  for (std::size_t k = 0; k < h.size(); k += 2) h[k] = {};
  const std::size_t active = h.n_active();
  EXPECT_EQ(active, h.size() / 2);
  EXPECT_EQ(h.records().size(), active);

  // Move one particle far from its neighbours: its old pairs vanish, new ones start at zero.
  const std::int64_t moved_tag = cloud.system.particles.tag[5];
  cloud.system.particles.clear_ghosts();
  cloud.system.particles.x[5] += Vec3{2.5, 2.5, 2.5};
  cloud.build();
  h.sync(cloud.system.particles, cloud.list());
  const auto tags = entry_tags(cloud);
  std::size_t touching_moved = 0;
  for (std::size_t k = 0; k < tags.size(); ++k) {
    if (tags[k].first == moved_tag || tags[k].second == moved_tag) {
      ++touching_moved;
      EXPECT_EQ(h[k], Vec3{});
    } else if (h[k] != Vec3{}) {
      EXPECT_EQ(h[k], pair_value(tags[k].first, tags[k].second));
    }
  }
  EXPECT_GT(touching_moved, 0u);
}

TEST(ContactHistory, SaveLoadIntoFreshHistoryIsBitExact) {
  Cloud cloud(NeighborStorage::half);
  ContactHistory h;
  h.sync(cloud.system.particles, cloud.list());
  fill_with_pair_values(h, cloud);
  h[0] = {-0.0, 0.0, -0.0};  // the sign of zero survives too
  h[1] = {};

  ByteWriter w;
  h.save_state(w);
  // Records: canonical (tag_lo < tag_hi), sorted, the active ones only.
  const auto recs = h.records();
  EXPECT_EQ(recs.size(), h.size() - 1);
  for (std::size_t k = 0; k < recs.size(); ++k) {
    EXPECT_LT(recs[k].tag_lo, recs[k].tag_hi);
    if (k > 0) {
      EXPECT_LT(std::tie(recs[k - 1].tag_lo, recs[k - 1].tag_hi),
                std::tie(recs[k].tag_lo, recs[k].tag_hi));
    }
    if (recs[k].xi != Vec3{}) {
      EXPECT_EQ(recs[k].xi, pair_value(recs[k].tag_lo, recs[k].tag_hi));
    }
  }

  ContactHistory fresh;
  ByteReader r(w.bytes());
  fresh.load_state(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(fresh.n_active(), recs.size());  // pending until the next sync
  // A pending state saves as it was loaded.
  ByteWriter again;
  fresh.save_state(again);
  EXPECT_EQ(again.bytes(), w.bytes());

  fresh.sync(cloud.system.particles, cloud.list());
  EXPECT_TRUE(same_bits(fresh.values(), h.values()));
  EXPECT_TRUE(std::signbit(fresh[0].x));
  EXPECT_FALSE(std::signbit(fresh[1].x));

  // Loaded, then applied to a list built after a reorder: the same values by tag pair.
  Cloud reordered(NeighborStorage::half);
  reordered.permute(reordered.reversed_order());
  ContactHistory moved;
  ByteReader r2(w.bytes());
  moved.load_state(r2);
  moved.sync(reordered.system.particles, reordered.list());
  const auto tags = entry_tags(reordered);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < tags.size(); ++k) {
    const Vec3 want = h.find(tags[k].first, tags[k].second);
    EXPECT_EQ(moved[k], want);
    checked += want != Vec3{};
  }
  EXPECT_GT(checked, 50u);

  // Loading replaces whatever was there.
  ByteReader r3(w.bytes());
  h[2] = {9, 9, 9};
  h.load_state(r3);
  h.sync(cloud.system.particles, cloud.list());
  EXPECT_TRUE(same_bits(h.values(), fresh.values()));
}

TEST(ContactHistory, FullListRowsKeepTheirOwnValues) {
  // In a full list each pair has two entries whose histories differ in the last bits; after
  // a rebuild each row must get exactly its own value back, not its partner's negative.
  Cloud cloud(NeighborStorage::full);
  ContactHistory h;
  h.sync(cloud.system.particles, cloud.list());
  auto tags = entry_tags(cloud);
  auto own_value = [](std::int64_t a, std::int64_t b) {
    return pair_value(a, b) * (a < b ? 1.0 : 1.0 + 1e-12);
  };
  for (std::size_t k = 0; k < tags.size(); ++k) h[k] = own_value(tags[k].first, tags[k].second);
  EXPECT_EQ(h.records().size(), h.size());  // both orientations are kept

  cloud.permute(cloud.reversed_order());
  h.sync(cloud.system.particles, cloud.list());
  tags = entry_tags(cloud);
  ASSERT_EQ(tags.size(), h.size());
  for (std::size_t k = 0; k < tags.size(); ++k)
    ASSERT_EQ(h[k], own_value(tags[k].first, tags[k].second)) << "entry " << k;

  // A full-list state applied to a half list gives each pair one of its values.
  Cloud half(NeighborStorage::half);
  ByteWriter w;
  h.save_state(w);
  ContactHistory hh;
  ByteReader r(w.bytes());
  hh.load_state(r);
  hh.sync(half.system.particles, half.list());
  const auto half_tags = entry_tags(half);
  for (std::size_t k = 0; k < half_tags.size(); ++k)
    EXPECT_EQ(hh[k], own_value(half_tags[k].first, half_tags[k].second));
}

TEST(ContactHistory, RefusesCorruptState) {
  ByteWriter w;
  w.put<std::uint32_t>(99);
  w.put<std::uint64_t>(0);
  ContactHistory h;
  ByteReader r(w.bytes());
  EXPECT_THROW(h.load_state(r), Error);

  ByteWriter bad;
  bad.put<std::uint32_t>(1);
  ContactHistoryRecord rec;
  rec.tag_lo = 5;
  rec.tag_hi = 3;  // not canonical
  bad.put_vector(std::vector<ContactHistoryRecord>{rec});
  ByteReader r2(bad.bytes());
  EXPECT_THROW(h.load_state(r2), Error);

  ByteWriter truncated;
  truncated.put<std::uint32_t>(1);
  truncated.put<std::uint64_t>(4);
  ByteReader r3(truncated.bytes());
  EXPECT_THROW(h.load_state(r3), Error);
}

TEST(ContactHistory, ClearZeroesEverything) {
  Cloud cloud(NeighborStorage::half);
  ContactHistory h;
  h.sync(cloud.system.particles, cloud.list());
  fill_with_pair_values(h, cloud);
  h.clear();
  EXPECT_EQ(h.n_active(), 0u);
  cloud.permute(cloud.reversed_order());
  h.sync(cloud.system.particles, cloud.list());
  EXPECT_EQ(h.n_active(), 0u);
}
