#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/substrate.hpp"

using namespace mesopart;

namespace {

const double kSqrt3 = std::sqrt(3.0);

// For every sphere: the distance to its nearest other sphere (minimum image on periodic axes)
// and how many spheres sit at that distance (to 1e-9 relative). All pairs, the slow way.
struct Neighbours {
  std::vector<double> nearest;
  std::vector<int> count;
};
Neighbours nearest_neighbours(const Box& box, const std::vector<Vec3>& x) {
  Neighbours out{std::vector<double>(x.size(), std::numeric_limits<double>::infinity()),
                 std::vector<int>(x.size(), 0)};
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<double> d;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (j != i) d.push_back(norm(box.min_image(x[i] - x[j])));
    if (d.empty()) continue;
    out.nearest[i] = *std::min_element(d.begin(), d.end());
    for (const double dj : d)
      if (dj < out.nearest[i] * (1.0 + 1e-9)) ++out.count[i];
  }
  return out;
}

System system_in(const Box& box) {
  System s;
  s.box = box;
  Species substrate;
  substrate.name = "substrate";
  substrate.frozen = true;
  s.species.add(substrate);
  Species grain;
  grain.name = "grain";
  s.species.add(grain);
  return s;
}

SheetOptions options(double radius, double z) {
  SheetOptions o;
  o.radius = radius;
  o.mass = 2.0;
  o.species = 0;
  o.z = z;
  return o;
}

}  // namespace

TEST(Substrate, CommensuratePeriodicHexagonalSheetIsPerfectAcrossTheSeam) {
  // 10 touching spheres of diameter 1 per row, 12 rows sqrt(3)/2 apart: commensurate exactly.
  const Box box({0, 0, 0}, {10.0, 12 * kSqrt3 / 2, 5.0});
  System s = system_in(box);
  s.particles.add({1, 1, 3}, {}, 1.0, 0.5, 1, 41);  // a grain already there: tags continue
  const std::size_t added = add_substrate_sheet(s, options(0.5, 0.5));
  EXPECT_EQ(added, 120u);
  ASSERT_EQ(s.particles.n_local(), 121u);
  const SheetLayout layout = plan_substrate_sheet(box, options(0.5, 0.5));
  EXPECT_EQ(layout.columns, 10);
  EXPECT_EQ(layout.rows, 12);
  EXPECT_TRUE(layout.seamless_x);
  EXPECT_TRUE(layout.seamless_y);
  EXPECT_NEAR(layout.spacing, 1.0, 1e-12);
  EXPECT_NEAR(layout.row_spacing, kSqrt3 / 2, 1e-12);
  EXPECT_NEAR(layout.nearest_neighbor_distance, 1.0, 1e-12);

  std::vector<Vec3> x(s.particles.x.begin() + 1, s.particles.x.end());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t i = k + 1;
    EXPECT_EQ(s.particles.tag[i], 42 + static_cast<std::int64_t>(k));
    EXPECT_EQ(s.particles.species[i], 0);
    EXPECT_EQ(s.particles.radius[i], 0.5);
    EXPECT_EQ(s.particles.mass[i], 2.0);
    EXPECT_EQ(s.particles.v[i], Vec3{});
    EXPECT_EQ(x[k].z, 0.5);
    EXPECT_TRUE(box.contains(x[k]));
  }
  // Every sphere, at the edge or not, has six neighbours at exactly one spacing.
  const Neighbours nn = nearest_neighbours(box, x);
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_NEAR(nn.nearest[k], 1.0, 1e-12) << k;
    EXPECT_EQ(nn.count[k], 6) << k;
  }
}

TEST(Substrate, IncommensurateBoxStretchesThePitchByTheSmallestFactor) {
  // 10.7 / 1 -> 10 columns of 1.07; 9.5 / (sqrt(3)/2) = 10.97 -> 10 rows (even) of 0.95.
  const Box box({-2, 1, 0}, {8.7, 10.5, 4.0});
  const SheetLayout layout = plan_substrate_sheet(box, options(0.5, 1.0));
  EXPECT_EQ(layout.columns, 10);
  EXPECT_EQ(layout.rows, 10);
  EXPECT_NEAR(layout.spacing, 1.07, 1e-12);
  EXPECT_NEAR(layout.row_spacing, 0.95, 1e-12);
  // The smallest stretch: one more column or two more rows would come closer than nominal.
  EXPECT_LT(10.7 / 11, 1.0);
  EXPECT_LT(9.5 / 12, kSqrt3 / 2);
  const double expected_nearest = std::min(1.07, std::hypot(0.535, 0.95));
  EXPECT_NEAR(layout.nearest_neighbor_distance, expected_nearest, 1e-12);
  ASSERT_EQ(layout.positions.size(), 100u);
  // Across the seam the minimum-image neighbour is one (stretched) spacing away, like inside.
  const Neighbours nn = nearest_neighbours(box, layout.positions);
  for (std::size_t k = 0; k < layout.positions.size(); ++k) {
    EXPECT_NEAR(nn.nearest[k], expected_nearest, 1e-12) << k;
    EXPECT_EQ(nn.count[k], 2) << k;  // the in-row pair; the diagonals are farther here
    EXPECT_TRUE(box.contains(layout.positions[k]));
  }
  // Explicitly: the first and last sphere of row 0 are neighbours through the x boundary.
  const Vec3 first = layout.positions[0], last = layout.positions[9];
  EXPECT_NEAR(last.x - first.x, 9 * 1.07, 1e-12);
  EXPECT_NEAR(norm(box.min_image(last - first)), 1.07, 1e-12);
}

TEST(Substrate, FusedSpacingAndRowParityOnPeriodicY) {
  // Spacing 0.6 < 2 r = 1: fused. Rows 0.6 sqrt(3)/2 = 0.5196 apart; 5.0 / 0.5196 = 9.62 ->
  // 9 rows would not repeat the row shift, so 8 rows.
  const Box box({0, 0, 0}, {6.0, 5.0, 3.0});
  SheetOptions o = options(0.5, 0.2);
  o.spacing = 0.6;
  const SheetLayout layout = plan_substrate_sheet(box, o);
  EXPECT_EQ(layout.columns, 10);
  EXPECT_EQ(layout.rows, 8);
  EXPECT_NEAR(layout.row_spacing, 5.0 / 8, 1e-12);
  const Neighbours nn = nearest_neighbours(box, layout.positions);
  for (std::size_t k = 0; k < layout.positions.size(); ++k)
    EXPECT_NEAR(nn.nearest[k], 0.6, 1e-12) << k;
}

TEST(Substrate, SquareLatticeSeamless) {
  const Box box({0, 0, 0}, {5.0, 4.2, 3.0});
  SheetOptions o = options(0.25, 0.0);
  o.lattice = SheetOptions::Lattice::square;
  const SheetLayout layout = plan_substrate_sheet(box, o);
  EXPECT_EQ(layout.columns, 10);
  EXPECT_EQ(layout.rows, 8);
  EXPECT_NEAR(layout.spacing, 0.5, 1e-12);
  EXPECT_NEAR(layout.row_spacing, 4.2 / 8, 1e-12);
  EXPECT_NEAR(layout.nearest_neighbor_distance, 0.5, 1e-12);
  ASSERT_EQ(layout.positions.size(), 80u);
  EXPECT_NEAR(layout.positions[0].x, 0.25, 1e-12);
  EXPECT_NEAR(layout.positions[0].y, 4.2 / 16, 1e-12);
  EXPECT_NEAR(layout.positions[13].x, 3 * 0.5 + 0.25, 1e-12);  // row 1, column 3
  EXPECT_NEAR(layout.positions[13].y, 1.5 * 4.2 / 8, 1e-12);
  const Neighbours nn = nearest_neighbours(box, layout.positions);
  for (std::size_t k = 0; k < layout.positions.size(); ++k) {
    EXPECT_NEAR(nn.nearest[k], 0.5, 1e-12) << k;
    EXPECT_EQ(nn.count[k], 2) << k;  // left and right; rows are 0.525 apart
  }
}

TEST(Substrate, BoundedRegionKeepsSpheresInsideAtTheNominalSpacing) {
  // A sub-region of a periodic box: spheres lie wholly inside it at the nominal spacing.
  const Box box({0, 0, 0}, {10.0, 10.0, 4.0});
  SheetOptions o = options(0.5, 2.0);
  o.region = std::pair<Vec3, Vec3>{{1.0, 2.0, 0.0}, {5.3, 4.0, 0.0}};
  const SheetLayout layout = plan_substrate_sheet(box, o);
  EXPECT_FALSE(layout.seamless_x);
  EXPECT_FALSE(layout.seamless_y);
  // x: 4.3 - 1 = 3.3 of room for centres -> 4 columns (span 3), the slack of 0.3 fits no
  // half-spacing shift, so odd rows hold 3. y: 1.0 of room / 0.866 -> 2 rows.
  EXPECT_EQ(layout.columns, 4);
  EXPECT_EQ(layout.rows, 2);
  ASSERT_EQ(layout.positions.size(), 7u);
  EXPECT_NEAR(layout.spacing, 1.0, 1e-12);
  EXPECT_NEAR(layout.row_spacing, kSqrt3 / 2, 1e-12);
  for (const Vec3& x : layout.positions) {
    EXPECT_GE(x.x - 0.5, 1.0 - 1e-12);
    EXPECT_LE(x.x + 0.5, 5.3 + 1e-12);
    EXPECT_GE(x.y - 0.5, 2.0 - 1e-12);
    EXPECT_LE(x.y + 0.5, 4.0 + 1e-12);
    EXPECT_EQ(x.z, 2.0);
  }
  // Centred: the 4-sphere row spans [1.65, 4.65] (slack 0.3 split evenly).
  EXPECT_NEAR(layout.positions[0].x, 1.65, 1e-12);
  EXPECT_NEAR(layout.positions[4].x, 2.15, 1e-12);
  EXPECT_NEAR(layout.positions[0].y, 3.0 - kSqrt3 / 4, 1e-12);
  const Neighbours nn = nearest_neighbours(box, layout.positions);
  for (std::size_t k = 0; k < layout.positions.size(); ++k)
    EXPECT_NEAR(nn.nearest[k], 1.0, 1e-12) << k;

  // A bounded box behaves the same without a region.
  const Box walls({1.0, 2.0, 0.0}, {5.3, 4.0, 4.0}, {false, false, false});
  const SheetLayout in_walls = plan_substrate_sheet(walls, options(0.5, 2.0));
  ASSERT_EQ(in_walls.positions.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(in_walls.positions[k], layout.positions[k]);

  // With room for the half-spacing shift (3.6 for centres: slack 0.6 >= 0.5) the shifted rows
  // are full too, and the pattern [0.55, 4.05] is centred in [0.5, 4.1].
  const Box wider({0.0, 0.0, 0.0}, {4.6, 2.0, 4.0}, {false, false, false});
  const SheetLayout full = plan_substrate_sheet(wider, options(0.5, 2.0));
  ASSERT_EQ(full.positions.size(), 8u);
  EXPECT_NEAR(full.positions[0].x, 0.55, 1e-12);
  EXPECT_NEAR(full.positions[4].x, 1.05, 1e-12);
  EXPECT_NEAR(full.positions[7].x, 4.05, 1e-12);
}

TEST(Substrate, RefusesBadInputWithAHint) {
  const Box box = Box::cube(10.0);
  System s = system_in(box);
  auto expect_error = [&](SheetOptions o, const std::string& text) {
    try {
      add_substrate_sheet(s, o);
      ADD_FAILURE() << "expected an Error mentioning '" << text << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  SheetOptions o = options(0.0, 1.0);
  expect_error(o, "radius 0 must be positive");
  o = options(0.5, 1.0);
  o.spacing = -1.0;
  expect_error(o, "spacing -1 must be zero");
  o.spacing = 0.01;
  expect_error(o, "coincide");
  o = options(0.5, 1.0);
  o.region = std::pair<Vec3, Vec3>{{-1.0, 0.0, 0.0}, {5.0, 5.0, 0.0}};
  expect_error(o, "must be a non-empty part of the box");
  o.region = std::pair<Vec3, Vec3>{{2.0, 3.0, 0.0}, {5.0, 3.0, 0.0}};
  expect_error(o, "must be a non-empty part of the box");
  o.region = std::pair<Vec3, Vec3>{{2.0, 3.0, 0.0}, {2.8, 6.0, 0.0}};
  expect_error(o, "too narrow for a sphere of radius 0.5");
  o = options(0.5, 10.0);
  expect_error(o, "outside the box");
  o = options(6.0, 1.0);
  expect_error(o, "too short");  // a periodic 10 box cannot hold spheres 12 apart
  o = options(0.5, 1.0);
  o.species = 2;
  expect_error(o, "species index 2 is not defined");
  EXPECT_EQ(s.particles.n_local(), 0u);

  // A hint comes with the errors a user can fix by changing the geometry.
  o = options(0.5, 1.0);
  o.region = std::pair<Vec3, Vec3>{{2.0, 3.0, 0.0}, {2.8, 6.0, 0.0}};
  try {
    plan_substrate_sheet(box, o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_FALSE(e.hint().empty());
  }
  // Hexagonal rows on a seamless y axis come in pairs: a box 1.5 long holds only one row.
  const Box thin({0, 0, 0}, {10.0, 1.5, 5.0});
  EXPECT_THROW(plan_substrate_sheet(thin, options(0.5, 1.0)), Error);
  SheetOptions square = options(0.5, 1.0);
  square.lattice = SheetOptions::Lattice::square;
  EXPECT_EQ(plan_substrate_sheet(thin, square).positions.size(), 10u);
  // A bounded strip one sphere wide has no room for the shift of a second hexagonal row.
  const Box strip({0, 0, 0}, {1.2, 5.0, 5.0}, {false, false, false});
  try {
    plan_substrate_sheet(strip, options(0.5, 1.0));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(e.hint().find("square"), std::string::npos) << e.hint();
  }
  EXPECT_EQ(plan_substrate_sheet(strip, square).positions.size(), 5u);
}
