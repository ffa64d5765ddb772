#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/lattice.hpp"

using namespace mesopart;

namespace {

// Smallest minimum-image distance and how many sites lie at it from site 0.
std::pair<double, int> nearest_neighbors(const std::vector<Vec3>& x, const Box& box) {
  double best = 1e300;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      best = std::min(best, norm(box.min_image(x[i] - x[j])));
  int count = 0;
  for (std::size_t j = 1; j < x.size(); ++j)
    if (std::abs(norm(box.min_image(x[0] - x[j])) - best) < 1e-9) ++count;
  return {best, count};
}

}  // namespace

TEST(Lattice, CountsAndNearestNeighbours) {
  const double a = 1.7;
  const std::array<int, 3> cells{4, 5, 3};
  const Box box({0, 0, 0}, {4 * a, 5 * a, 3 * a});
  struct Case {
    LatticeType type;
    int per_cell;
    double nn;
    int coordination;
  };
  for (const Case& c :
       {Case{LatticeType::sc, 1, a, 6}, Case{LatticeType::bcc, 2, a * std::sqrt(3.0) / 2.0, 8},
        Case{LatticeType::fcc, 4, a / std::sqrt(2.0), 12}}) {
    SCOPED_TRACE(lattice_name(c.type));
    const auto x = lattice_positions(c.type, cells, a);
    EXPECT_EQ(x.size(), static_cast<std::size_t>(4 * 5 * 3 * c.per_cell));
    EXPECT_EQ(sites_per_cell(c.type), c.per_cell);
    const auto [nn, coordination] = nearest_neighbors(x, box);
    EXPECT_NEAR(nn, c.nn, 1e-12);
    EXPECT_NEAR(nn, a * nearest_neighbor_distance_factor(c.type), 1e-12);
    EXPECT_EQ(coordination, c.coordination);
  }
}

TEST(Lattice, OriginShiftsAllSites) {
  const auto x = lattice_positions(LatticeType::bcc, {1, 1, 1}, 2.0, {10, 20, 30});
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0], (Vec3{10, 20, 30}));
  EXPECT_EQ(x[1], (Vec3{11, 21, 31}));
}

TEST(Lattice, ConstantForDensity) {
  for (auto type : {LatticeType::sc, LatticeType::bcc, LatticeType::fcc}) {
    const double a = lattice_constant_for_density(type, 0.8442);
    EXPECT_NEAR(sites_per_cell(type) / (a * a * a), 0.8442, 1e-12);
  }
  EXPECT_THROW(lattice_constant_for_density(LatticeType::fcc, 0.0), Error);
}

TEST(Lattice, ForCountFccFourThousandIsTenCubed) {
  const Box box = Box::cube(16.796);
  const auto cells = lattice_cells_for_count(LatticeType::fcc, 4000, box);
  EXPECT_EQ(cells, (std::array<int, 3>{10, 10, 10}));
  const auto x = lattice_for_count(LatticeType::fcc, 4000, box);
  ASSERT_EQ(x.size(), 4000u);
  const auto [nn, coordination] = nearest_neighbors(x, box);
  EXPECT_NEAR(nn, 1.6796 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(coordination, 12);  // the lattice is periodic with the box
  EXPECT_EQ(lattice_cells_for_count(LatticeType::sc, 1000, box), (std::array<int, 3>{10, 10, 10}));
  EXPECT_EQ(lattice_cells_for_count(LatticeType::sc, 1001, box), (std::array<int, 3>{11, 10, 10}));
}

TEST(Lattice, ForCountGivesDistinctSitesInsideTheBox) {
  const Box box({-1, 2, 0}, {5, 5, 12}, {true, false, true});
  for (auto type : {LatticeType::sc, LatticeType::bcc, LatticeType::fcc})
    for (std::size_t n : {1u, 7u, 250u, 1001u}) {
      SCOPED_TRACE(lattice_name(type) + " n=" + std::to_string(n));
      const auto cells = lattice_cells_for_count(type, n, box);
      const auto x = lattice_for_count(type, n, box);
      ASSERT_EQ(x.size(), n);
      std::set<std::tuple<double, double, double>> distinct;
      for (const Vec3& s : x) {
        EXPECT_TRUE(box.contains(s)) << s.x << " " << s.y << " " << s.z;
        distinct.insert({s.x, s.y, s.z});
      }
      EXPECT_EQ(distinct.size(), n);
      const std::size_t per = static_cast<std::size_t>(sites_per_cell(type));
      EXPECT_GE(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]) * per, n);
    }
  EXPECT_TRUE(lattice_for_count(LatticeType::fcc, 0, box).empty());
}

TEST(Lattice, NamesRoundTripAndUnknownIsAnError) {
  for (auto type : {LatticeType::sc, LatticeType::bcc, LatticeType::fcc})
    EXPECT_EQ(lattice_type_from_name(lattice_name(type)), type);
  EXPECT_THROW(lattice_type_from_name("hcp"), Error);
  EXPECT_THROW(lattice_positions(LatticeType::sc, {0, 1, 1}, 1.0), Error);
  EXPECT_THROW(lattice_positions(LatticeType::sc, {1, 1, 1}, -1.0), Error);
}
