// Rigid-body mechanics without dynamics: members placed from the body state, body force and
// torque summed from member forces, the molecular virial, lattice placement, thermal
// velocities, the same-body neighbour filter and the set-up checks.
#include <gtest/gtest.h>

#include <cmath>

#include "mesopart/bodies/body_placement.hpp"
#include "mesopart/bodies/rigid_bodies.hpp"
#include "mesopart/comm/serial_comm.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/neighbor/all_pairs.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

System empty_system(double length) {
  System s;
  s.box = Box({0, 0, 0}, {length, length, length}, {true, true, true});
  s.species.add({"A", 1.0, 0.5});
  return s;
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(RigidBodies, MembersArePlacedFromComAndOrientation) {
  System s = empty_system(20.0);
  const Shape cube = cube_of_spheres(2, 1.0, 3.0);
  const int type = add_body_type(s.bodies, "cube", 1.0);
  const Quat q = from_axis_angle({1, 2, 3}, 0.7);
  const Vec3 com{5, 6, 7}, v{0.1, -0.2, 0.3}, l_space{0.5, -1.0, 2.0};
  add_body(s, cube, type, 0, com, q, v, l_space, 100);
  ASSERT_EQ(s.particles.n_local(), 8u);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.particles.tag[0], 100);
  EXPECT_EQ(s.particles.body[7], 0);
  EXPECT_DOUBLE_EQ(s.particles.mass[3], 3.0);  // members carry the body mass
  expect_vec_near(space_angular_momentum(rotor_of(s.bodies, 0)), l_space, 1e-13);
  const Vec3 omega = body_space_angular_velocity(s.bodies, 0);
  // L = I omega with I = m a^2/6 (isotropic for a cube).
  expect_vec_near(omega * (3.0 / 6.0), l_space, 1e-12);
  for (std::size_t k = 0; k < 8; ++k) {
    const Vec3 d = rotate(q, cube.spheres[k].offset);
    expect_vec_near(s.particles.x[k], com + d, 1e-14);
    expect_vec_near(s.particles.v[k], v + cross(omega, d), 1e-13);
  }
  // Members keep their positions through a reorder; the indices are refreshed.
  s.particles.permute_local({7, 6, 5, 4, 3, 2, 1, 0});
  s.bodies.com[0] += Vec3{1, 0, 0};
  place_members(s);
  for (std::size_t k = 0; k < 8; ++k) {
    const auto i = static_cast<std::size_t>(7 - k);
    expect_vec_near(s.particles.x[i], com + Vec3{1, 0, 0} + rotate(q, cube.spheres[k].offset),
                    1e-14);
  }
}

TEST(RigidBodies, PlacementHonoursImageCounters) {
  System s = empty_system(4.0);
  const int type = add_body_type(s.bodies, "rod", 1.0);
  add_body(s, rod_of_spheres(3, 0.5, 0.0, 1.0), type, 0, {3.8, 2, 2}, Quat::identity(), {}, {}, 0);
  // Wrap as the Comm does: the unwrapped position stays com + offset.
  SerialComm comm;
  comm.build(s.particles, s.box, 0.5);
  s.particles.clear_ghosts();
  s.bodies.com[0] += Vec3{0.5, 0, 0};  // the com leaves the box; it is never wrapped
  place_members(s);
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3 unwrapped = s.box.unwrap(s.particles.x[i], s.particles.image[i]);
    EXPECT_NEAR(unwrapped.x, 4.3, 1e-14);
  }
}

TEST(RigidBodies, ForceAndTorqueAreSumsOverMembers) {
  System s = empty_system(20.0);
  const int type = add_body_type(s.bodies, "rod", 1.0);
  const Shape rod = rod_of_spheres(3, 1.0, 0.0, 2.0);  // spheres at z = -1, 0, 1
  add_body(s, rod, type, 0, {10, 10, 10}, Quat::identity(), {}, {}, 0);
  ParticleData& p = s.particles;
  // Equal and opposite x forces on the two end spheres: no net force, a torque about y.
  std::size_t top = 0, bottom = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    if (p.x[i].z > 10.5) top = i;
    if (p.x[i].z < 9.5) bottom = i;
  }
  p.f[top] = {1, 0, 0};
  p.f[bottom] = {-1, 0, 0};
  reduce_member_forces(s);
  expect_vec_near(s.bodies.force[0], {0, 0, 0}, 1e-15);
  // (0,0,1) x (1,0,0) + (0,0,-1) x (-1,0,0) = (0,1,0) + (0,1,0)
  expect_vec_near(s.bodies.torque[0], {0, 2, 0}, 1e-14);
  p.f[top] = {0, 0, 3};
  p.f[bottom] = {0, 0, 0};
  reduce_member_forces(s);
  expect_vec_near(s.bodies.force[0], {0, 0, 3}, 1e-15);
  expect_vec_near(s.bodies.torque[0], {0, 0, 0}, 1e-14);
  // The member virial is the lever arm times the force: zz = 1 * 3.
  EXPECT_NEAR(member_virial(s)(2, 2), 3.0, 1e-14);
  EXPECT_NEAR(member_virial(s)(0, 0), 0.0, 1e-14);
}

TEST(RigidBodies, NeighbourListSkipsPairsInsideOneBody) {
  System s = empty_system(4.4);
  const Shape cube = cube_of_spheres(3, 1.2, 1.0);
  const int type = add_body_type(s.bodies, "cube", 1.2);
  BodyLatticeOptions options;
  options.count = 8;
  options.region_lo = {0, 0, 0};
  options.region_hi = {4.4, 4.4, 4.4};
  options.orientation = BodyOrientation::random;
  options.seed = 5;
  add_bodies_on_lattice(s, cube, type, 0, options);
  // A few free particles too.
  for (int k = 0; k < 5; ++k) s.particles.add({0.3 + k, 3.1, 0.2 * k}, {}, 1.0, 0.2, 0, 1000 + k);
  const double rc = 1.0;
  ForceEvaluator evaluator(NeighborList(0.2, NeighborStorage::half));
  evaluator.list().set_species_cutoffs(PairTable<double>(1, rc));
  evaluator.rebuild(s);
  const NeighborList& list = evaluator.list();
  const ParticleData& p = s.particles;
  std::vector<std::pair<std::int64_t, std::int64_t>> listed;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (const std::uint32_t j : list.neighbors(i))
      if (norm(p.x[i] - p.x[j]) < rc)
        listed.emplace_back(std::min(p.tag[i], p.tag[j]), std::max(p.tag[i], p.tag[j]));
  std::sort(listed.begin(), listed.end());
  std::vector<std::pair<std::int64_t, std::int64_t>> expected;
  std::vector<std::int32_t> body_of_tag(2000, -1);
  for (std::size_t i = 0; i < p.n_local(); ++i)
    body_of_tag[static_cast<std::size_t>(p.tag[i])] = p.body[i];
  for (const auto& [a, b] : all_pairs(p, s.box, [&](std::size_t, std::size_t) { return rc; })) {
    const std::int32_t ba = body_of_tag[static_cast<std::size_t>(a)];
    if (ba < 0 || ba != body_of_tag[static_cast<std::size_t>(b)]) expected.emplace_back(a, b);
  }
  EXPECT_GT(expected.size(), 50u);
  EXPECT_EQ(listed, expected);
}

TEST(RigidBodies, LatticeFitsTheBodiesAndRefusesTooMany) {
  System s = empty_system(10.0);
  const Shape rod = rod_of_spheres(5, 0.5, 0.0, 1.0);  // length 2.5 along z
  const int type = add_body_type(s.bodies, "rod", 2.5);
  BodyLatticeOptions options;
  options.count = 48;
  options.region_lo = {0, 0, 0};
  options.region_hi = {10, 10, 10};
  const auto cells = body_lattice_cells(rod, options);
  // Long along z: fewer cells along z than along x and y.
  EXPECT_LT(cells[2], cells[0]);
  EXPECT_GE(cells[0] * cells[1] * cells[2], 48);
  EXPECT_GE(10.0 / cells[2], 2.5);
  add_bodies_on_lattice(s, rod, type, 0, options);
  EXPECT_EQ(s.bodies.size(), 48u);
  EXPECT_EQ(s.particles.n_local(), 240u);
  options.count = 2000;
  try {
    add_bodies_on_lattice(s, rod, type, 0, options);
    FAIL() << "2000 rods cannot fit";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
}

TEST(RigidBodies, RandomOrientationsAreUniform) {
  // <R_zz> = 0 and <R_zz^2> = 1/3 for uniform rotations.
  double mean = 0.0, mean2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double zz =
        to_rotation_matrix(random_orientation(3, static_cast<std::uint64_t>(k)))(2, 2);
    mean += zz / n;
    mean2 += zz * zz / n;
  }
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(mean2, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(norm(random_orientation(1, 7)), 1.0, 1e-15);
}

TEST(RigidBodies, ThermalVelocitiesGiveKTPerDegreeOfFreedomAndNoDrift) {
  System s = empty_system(12.0);
  const int type = add_body_type(s.bodies, "cube", 1.0);
  BodyLatticeOptions options;
  options.count = 27;
  options.region_lo = {0, 0, 0};
  options.region_hi = {12, 12, 12};
  add_bodies_on_lattice(s, cube_of_spheres(2, 1.0, 2.0), type, 0, options);
  for (int k = 0; k < 10; ++k) s.particles.add({0.5 * k, 0.2, 0.2}, {}, 0.7, 0.1, 0, 5000 + k);
  assign_unit_velocities(s, 1.5, 9);
  const UnitKinetics k = unit_kinetics(s);
  EXPECT_EQ(k.translational_dof, 3 * 37 - 3);
  EXPECT_EQ(k.rotational_dof, 3 * 27);
  EXPECT_NEAR(k.translational_temperature(), 1.5, 1e-12);
  EXPECT_NEAR(k.rotational_temperature(), 1.5, 1e-12);
  expect_vec_near(unit_momentum(s), {0, 0, 0}, 1e-12);
  // Members move with their bodies.
  const ParticleData& p = s.particles;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (p.body[i] < 0) continue;
    const auto b = static_cast<std::size_t>(p.body[i]);
    const Vec3 d = p.x[i] - s.bodies.com[b];
    expect_vec_near(p.v[i], s.bodies.momentum[b] / s.bodies.mass[b] + cross(p.omega[i], d), 1e-12);
  }
}

TEST(RigidBodies, ChecksRefuseBodiesLargerThanHalfTheBox) {
  System s = empty_system(6.0);
  const int type = add_body_type(s.bodies, "rod", 1.0);
  add_body(s, rod_of_spheres(8, 0.5, 0.0, 1.0), type, 0, {3, 3, 3}, Quat::identity(), {}, {}, 0);
  try {
    check_bodies(s);
    FAIL() << "a rod of length 4 in a box of 6 must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than half the periodic box"), std::string::npos)
        << e.what();
  }
  System ok = empty_system(9.0);
  add_body_type(ok.bodies, "rod", 1.0);
  add_body(ok, rod_of_spheres(8, 0.5, 0.0, 1.0), 0, 0, {3, 3, 3}, Quat::identity(), {}, {}, 0);
  EXPECT_NO_THROW(check_bodies(ok));
}
