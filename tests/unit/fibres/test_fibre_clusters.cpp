#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_clusters.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"
#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {
namespace {

constexpr double kDelta = 0.1;
constexpr std::array<bool, 3> kNone{false, false, false};

// Rods of L = 3, D = 1 along x at y = z = 6, centres 3.05 apart (tips 0.05 apart: connected at
// delta = 0.1), the first centre at x0.
FibreSet chain_along_x(const Box& box, int count, double x0 = 1.5) {
  FibreSet f;
  f.box = box;
  for (int k = 0; k < count; ++k) f.add({x0 + 3.05 * k, 6, 6}, {1, 0, 0}, 3.0, 1.0);
  return f;
}

FibreClusters clusters_of(const FibreSet& f) {
  return find_fibre_clusters(f, find_fibre_contacts(f, kDelta), kDelta);
}

TEST(FibreClusters, AChainAroundThePeriodicBoxWrapsAlongItsAxisOnly) {
  // Four rods span 4 x 3.05 = 12.2: the last one touches the first one's image.
  const FibreSet f = chain_along_x(Box::cube(12.2), 4);
  const auto contacts = find_fibre_contacts(f, kDelta);
  ASSERT_EQ(contacts.size(), 4u);
  const FibreClusters c = find_fibre_clusters(f, contacts, kDelta);
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.size[0], 4u);
  EXPECT_EQ(c.wraps[0], (std::array<bool, 3>{true, false, false}));
  EXPECT_EQ(c.spans[0], kNone);  // no bounded axis
  EXPECT_TRUE(c.percolates(0, 0));
  EXPECT_FALSE(c.percolates(0, 1));
}

TEST(FibreClusters, TheSameChainCutOnceDoesNotWrap) {
  FibreSet f = chain_along_x(Box::cube(12.2), 4);
  // Remove the third rod: 0 - 1 and 3 - 0 (through the boundary) remain, no loop.
  f.centre.erase(f.centre.begin() + 2);
  f.axis.erase(f.axis.begin() + 2);
  f.length.erase(f.length.begin() + 2);
  f.diameter.erase(f.diameter.begin() + 2);
  const FibreClusters c = clusters_of(f);
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.size[0], 3u);
  EXPECT_EQ(c.wraps[0], kNone);
  // The unwrapping: the rod at x = 10.65 joins rod 0 through its image at x = -1.55.
  EXPECT_EQ(c.image[0], (Image{0, 0, 0}));
  EXPECT_EQ(c.image[1], (Image{0, 0, 0}));
  EXPECT_EQ(c.image[2], (Image{-1, 0, 0}));
}

TEST(FibreClusters, ReachingBothFacesWithoutClosingThroughTheBoundaryIsNotWrapping) {
  // In a box of 12.6 the chain runs from x = 0 to 12.15 but the last tip is 0.45 > delta from
  // the first one's image: one cluster touching both faces, no wrap.
  const FibreClusters c = clusters_of(chain_along_x(Box::cube(12.6), 4));
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.wraps[0], kNone);
}

TEST(FibreClusters, ADiagonalChainWrapsAlongTwoAxes) {
  // Rods along (1, 1, 0) whose centres step by (3, 3, 0): four steps close the loop around x
  // and y at once (winding (1, 1, 0)).
  FibreSet f;
  f.box = Box::cube(12.0);
  for (int k = 0; k < 4; ++k) f.add({3.0 * k, 3.0 * k, 6}, {1, 1, 0}, 4.3, 1.0);
  const FibreClusters c = clusters_of(f);
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.wraps[0], (std::array<bool, 3>{true, true, false}));
}

TEST(FibreClusters, APairBondedThroughTwoImagesWraps) {
  // Spheres of D = 1 at x = 0.1 and 0.7 in a box 1.2 long: they overlap directly and through
  // the image of the second at -0.5, two contacts whose loop winds once around x.
  FibreSet f;
  f.box = Box({0, 0, 0}, {1.2, 5, 5});
  f.add({0.1, 2.5, 2.5}, {0, 0, 1}, 1.0, 1.0);
  f.add({0.7, 2.5, 2.5}, {0, 0, 1}, 1.0, 1.0);
  const auto contacts = find_fibre_contacts(f, 0.05);
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[0].shift, (Image{-1, 0, 0}));
  EXPECT_EQ(contacts[1].shift, (Image{0, 0, 0}));
  const FibreClusters c = find_fibre_clusters(f, contacts, 0.05);
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.wraps[0], (std::array<bool, 3>{true, false, false}));
  // Either contact alone is a plain bond.
  EXPECT_EQ(find_fibre_clusters(f, {contacts[0]}, 0.05).wraps[0], kNone);
  EXPECT_EQ(find_fibre_clusters(f, {contacts[1]}, 0.05).wraps[0], kNone);
}

TEST(FibreClusters, SlabSpanningOnABoundedAxis) {
  // x bounded and 12.2 long: the chain's ends reach 0 and 12.15, within delta of both faces.
  const Box slab({0, 0, 0}, {12.2, 12.2, 12.2}, {false, true, true});
  FibreClusters c = clusters_of(chain_along_x(slab, 4));
  ASSERT_EQ(c.n_clusters(), 1u);
  EXPECT_EQ(c.spans[0], (std::array<bool, 3>{true, false, false}));
  EXPECT_EQ(c.wraps[0], kNone);  // bounded: no images, nothing wraps
  EXPECT_TRUE(c.percolates(0, 0));
  // Moved up by 0.2 the lowest point is 0.2 > delta from the lower face.
  c = clusters_of(chain_along_x(slab, 4, 1.7));
  EXPECT_EQ(c.spans[0], kNone);
  // One rod across a thin bounded slab spans it alone.
  FibreSet one;
  one.box = Box({0, 0, 0}, {10, 10, 2.5}, {true, true, false});
  one.add({5, 5, 1.25}, {0, 0, 1}, 2.4, 0.5);
  EXPECT_EQ(clusters_of(one).spans[0], (std::array<bool, 3>{false, false, true}));
}

// Six fibres far apart: the clusters come from hand-made contacts only.
FibreSet six_far_apart() {
  FibreSet f;
  f.box = Box::cube(100.0);
  for (int k = 0; k < 6; ++k) f.add({10.0 + 15 * k, 50, 50}, {0, 0, 1}, 2.0, 1.0);
  return f;
}

TEST(FibreClusters, IdsFollowTheLowestFibreWhateverTheContactOrder) {
  const FibreSet f = six_far_apart();
  // Clusters {0, 3}, {1}, {2, 4, 5}; the loop 2 - 4 - 5 - 2 closes consistently (no wrap).
  std::vector<FibreContact> contacts{{0, 3, {1, 0, 0}, 0.0},
                                     {2, 4, {0, 0, 0}, 0.0},
                                     {4, 5, {0, 1, 0}, 0.0},
                                     {5, 2, {0, -1, 0}, 0.0}};
  const FibreClusters ref = find_fibre_clusters(f, contacts, kDelta);
  EXPECT_EQ(ref.cluster_of, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 2}));
  EXPECT_EQ(ref.size, (std::vector<std::uint32_t>{2, 1, 3}));
  for (const auto& w : ref.wraps) EXPECT_EQ(w, kNone);
  EXPECT_EQ(ref.image[3], (Image{1, 0, 0}));
  EXPECT_EQ(ref.image[4], (Image{0, 0, 0}));
  EXPECT_EQ(ref.image[5], (Image{0, 1, 0}));
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(contacts.begin(), contacts.end(), rng);
    // Flip some to j < i (the same bond seen from the other end).
    for (FibreContact& b : contacts)
      if (rng() % 2) {
        std::swap(b.i, b.j);
        for (auto& s : b.shift) s = -s;
      }
    const FibreClusters c = find_fibre_clusters(f, contacts, kDelta);
    EXPECT_EQ(c.cluster_of, ref.cluster_of);
    EXPECT_EQ(c.size, ref.size);
    EXPECT_EQ(c.wraps, ref.wraps);
    EXPECT_EQ(c.image, ref.image);
  }
  // Closing the loop 2 - 4 - 5 - 2 with shift 0 instead winds it once along y.
  const FibreClusters wound = find_fibre_clusters(
      f, {{0, 3, {1, 0, 0}, 0}, {2, 4, {0, 0, 0}, 0}, {4, 5, {0, 1, 0}, 0}, {2, 5, {0, 0, 0}, 0}},
      kDelta);
  EXPECT_EQ(wound.wraps[2], (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(wound.wraps[0], kNone);
  const auto flags = percolating_fibres(wound, 1);
  EXPECT_EQ(flags, (std::vector<char>{0, 0, 1, 0, 1, 1}));
  EXPECT_EQ(percolating_fibres(wound, 0), (std::vector<char>(6, 0)));
  EXPECT_THROW(percolating_fibres(wound, 3), Error);
}

TEST(FibreClusters, SummaryByHand) {
  FibreSet f = six_far_apart();
  f.add({5, 5, 5}, {1, 0, 0}, 2.0, 1.0);  // fibre 6
  // Clusters {0, 1, 2} (with a loop: 4 contacts in all), {3, 4}, {5}, {6}.
  const std::vector<FibreContact> contacts{
      {0, 1, {0, 0, 0}, 0}, {1, 2, {0, 0, 0}, 0}, {0, 2, {0, 0, 0}, 0}, {3, 4, {0, 0, 0}, 0}};
  const FibreClusters c = find_fibre_clusters(f, contacts, kDelta);
  const FibreNetworkSummary s = summarize_fibre_network(c, contacts.size());
  EXPECT_EQ(s.fibres, 7u);
  EXPECT_EQ(s.contacts, 4u);
  EXPECT_EQ(s.clusters, 4u);
  EXPECT_DOUBLE_EQ(s.largest_fraction, 3.0 / 7.0);
  // Without the largest: sizes 2, 1, 1 -> (4 + 1 + 1) / (2 + 1 + 1).
  EXPECT_DOUBLE_EQ(s.mean_cluster_size, 1.5);
  EXPECT_DOUBLE_EQ(s.contacts_per_fibre, 8.0 / 7.0);
  EXPECT_EQ(s.wraps, kNone);
  EXPECT_EQ(s.spans, kNone);
  // One cluster only: nothing is left beside the largest.
  const FibreNetworkSummary single = analyse_fibre_network(chain_along_x(Box::cube(12.2), 4),
                                                           kDelta).summary;
  EXPECT_EQ(single.clusters, 1u);
  EXPECT_DOUBLE_EQ(single.largest_fraction, 1.0);
  EXPECT_DOUBLE_EQ(single.mean_cluster_size, 0.0);
  EXPECT_DOUBLE_EQ(single.contacts_per_fibre, 2.0);
  EXPECT_EQ(single.wraps, (std::array<bool, 3>{true, false, false}));
}

TEST(FibreClusters, BadContactsAreAnError) {
  const FibreSet f = six_far_apart();
  EXPECT_THROW(find_fibre_clusters(f, {{0, 6, {0, 0, 0}, 0}}, kDelta), Error);
  EXPECT_THROW(find_fibre_clusters(f, {{2, 2, {1, 0, 0}, 0}}, kDelta), Error);
  EXPECT_THROW(find_fibre_clusters(f, {{0, 1, {0, 0, 0}, 0}}, -1.0), Error);
  FibreSet bounded = f;
  bounded.box = Box({0, 0, 0}, {100, 100, 100}, {true, false, true});
  EXPECT_THROW(find_fibre_clusters(bounded, {{0, 1, {0, 1, 0}, 0}}, kDelta), Error);
  EXPECT_NO_THROW(find_fibre_clusters(bounded, {{0, 1, {1, 0, 0}, 0}}, kDelta));
}

TEST(FibreClusters, RandomNetworkAgreesWithABreadthFirstSearch) {
  // Clusters by another route: BFS over the contact graph, unwrapping as it goes; a bond whose
  // two ends disagree with the unwrapping winds the cluster.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FibreSet f;
  f.box = Box({0, 0, 0}, {14, 14, 14}, {true, true, false});
  for (int k = 0; k < 400; ++k)
    f.add({14 * u(rng), 14 * u(rng), 14 * u(rng)}, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5},
          4.0, 0.5);
  const auto contacts = find_fibre_contacts(f, kDelta);
  const FibreClusters c = find_fibre_clusters(f, contacts, kDelta);
  const std::size_t n = f.size();
  std::vector<std::vector<std::pair<std::uint32_t, Image>>> adj(n);
  for (const auto& b : contacts) {
    adj[b.i].push_back({b.j, b.shift});
    adj[b.j].push_back({b.i, Image{-b.shift[0], -b.shift[1], -b.shift[2]}});
  }
  std::vector<int> label(n, -1);
  std::vector<Image> image(n);
  std::vector<std::array<bool, 3>> wraps;
  std::vector<std::uint32_t> sizes;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    wraps.push_back(kNone);
    std::vector<std::uint32_t> queue{static_cast<std::uint32_t>(s)};
    label[s] = id;
    image[s] = {0, 0, 0};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t a = queue[q];
      ++sizes.back();
      for (const auto& [b, shift] : adj[a]) {
        const Image want{image[a][0] + shift[0], image[a][1] + shift[1], image[a][2] + shift[2]};
        if (label[b] < 0) {
          label[b] = id;
          image[b] = want;
          queue.push_back(b);
        } else {
          for (int k = 0; k < 3; ++k) wraps.back()[k] = wraps.back()[k] || want[k] != image[b][k];
        }
      }
    }
  }
  ASSERT_EQ(c.size, sizes);
  EXPECT_EQ(c.wraps, wraps);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(c.cluster_of[i], static_cast<std::uint32_t>(label[i]));
  // The test means something: a big cluster, and some wrap along x or y.
  EXPECT_GT(*std::max_element(sizes.begin(), sizes.end()), 100u);
  EXPECT_TRUE(summarize_fibre_network(c, contacts.size()).wraps[0] ||
              summarize_fibre_network(c, contacts.size()).wraps[1]);
}

}  // namespace
}  // namespace mesopart
