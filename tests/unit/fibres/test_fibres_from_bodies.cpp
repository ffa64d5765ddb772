#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "mesopart/bodies/body_placement.hpp"
#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/bodies/shape.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibres_from_bodies.hpp"
#include "mesopart/io/extxyz.hpp"

namespace mesopart {
namespace {

/// Rods of 10 touching spheres of diameter 0.5 (L = 5, L/D = 10) at random orientations, some
/// of them across the periodic boundary.
System random_rods(int count) {
  System s;
  s.box = Box({0, 0, 0}, {12, 13, 14}, {true, true, true});
  s.species.add({"bead", 1.0, 0.25});
  const int type = add_body_type(s.bodies, "rod", 5.0);
  const Shape rod = rod_of_spheres(10, 0.5, 0.0, 10.0);
  for (int k = 0; k < count; ++k) {
    const Vec3 com{std::fmod(3.7 * k, 12.0), std::fmod(5.3 * k, 13.0), std::fmod(1.9 * k, 14.0)};
    add_body(s, rod, type, 0, com, random_orientation(5, static_cast<std::uint64_t>(k)), {}, {},
             s.particles.next_tag());
  }
  return s;
}

std::vector<std::size_t> all_bodies(const System& s) {
  std::vector<std::size_t> b(s.bodies.size());
  for (std::size_t k = 0; k < b.size(); ++k) b[k] = k;
  return b;
}

TEST(FibresFromBodies, RodsAreSpherocylindersOfTheirLengthAndBeadDiameter) {
  const System s = random_rods(20);
  const FibreSet f = fibres_from_bodies(s, all_bodies(s), "test");
  ASSERT_EQ(f.size(), 20u);
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_NEAR(f.length[k], 5.0, 1e-12);
    EXPECT_NEAR(f.diameter[k], 0.5, 1e-12);
    EXPECT_NEAR(norm(f.axis[k]), 1.0, 1e-14);
    EXPECT_NEAR(std::abs(dot(f.axis[k], rotate(s.bodies.orientation[k], {0, 0, 1}))), 1.0,
                1e-14);
  }
}

TEST(FibresFromBodies, ATrajectoryFrameGivesTheSameFibres) {
  const System s = random_rods(20);
  std::stringstream text;
  write_extxyz_frame(text, s);
  const std::string path = ::testing::TempDir() + "fibres_frame.xyz";
  {
    std::ofstream out(path);
    out << text.str();
  }
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  ASSERT_TRUE(frame.has_body);
  const FibreSet a = fibres_from_bodies(s, all_bodies(s), "test");
  const FibreSet b = fibres_from_frame(frame, "test");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    // Same centre up to a box vector (the frame's is near the first sphere's wrapped position).
    const Vec3 d = s.box.min_image(a.centre[k] - b.centre[k]);
    EXPECT_NEAR(norm(d), 0.0, 1e-9) << "fibre " << k;
    EXPECT_NEAR(std::abs(dot(a.axis[k], b.axis[k])), 1.0, 1e-12);
    EXPECT_NEAR(b.length[k], 5.0, 1e-9);
    EXPECT_NEAR(b.diameter[k], 0.5, 1e-12);
  }
}

TEST(FibresFromBodies, CubesAreRefused) {
  System s;
  s.box = Box::cube(10);
  s.species.add({"bead", 1.0, 0.25});
  const int type = add_body_type(s.bodies, "cube", 1.0);
  add_body(s, cube_of_spheres(2, 1.0, 1.0), type, 0, {5, 5, 5}, Quat::identity(), {}, {}, 0);
  EXPECT_THROW(fibres_from_bodies(s, {0}, "test"), Error);
  EXPECT_THROW(fibres_from_bodies(s, {}, "test"), Error);
}

}  // namespace
}  // namespace mesopart
