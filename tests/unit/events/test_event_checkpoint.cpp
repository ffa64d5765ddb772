// Checkpoints of the event-driven engines: a state saved by save_state and loaded into a fresh
// engine built from the same start continues bit for bit (positions, velocities, orientations,
// collision counts and diagnostics after thousands more collisions), for hard spheres and hard
// cubes; a state from another count, box or engine kind, or a cut-off one, is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/events/hard_polyhedron_md.hpp"
#include "mesopart/events/hard_sphere_md.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/velocities.hpp"

using namespace mesopart;

namespace {

System fluid(std::size_t n, double phi, std::uint64_t seed) {
  System s;
  s.species.add({"A", 1.0, 0.5});
  const RadiusDistribution radii = RadiusDistribution::mono(0.5);
  s.box = Box::cube(box_length_for_packing_fraction(n, radii.mean_radius_cubed(), phi));
  insert_random(s, n, radii, 0, ParticleMass::fixed(1.0), seed);
  assign_maxwell_boltzmann(s.particles, 1.0, seed, 3);
  return s;
}

/// Bitwise equality of doubles (EXPECT_EQ on doubles is ==, which also holds for -0 vs 0).
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d)
      ASSERT_TRUE(same_bits(a[i][d], b[i][d]))
          << what << " of particle " << i << " axis " << d << ": " << a[i][d] << " vs " << b[i][d];
}

void expect_same_spheres(const HardSphereMD& a, const HardSphereMD& b) {
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_EQ(a.total_collisions(), b.total_collisions());
  EXPECT_EQ(a.collisions(), b.collisions());
  EXPECT_EQ(a.cell_crossings(), b.cell_crossings());
  EXPECT_EQ(a.stale_events(), b.stale_events());
  EXPECT_EQ(a.queue_size(), b.queue_size());
  EXPECT_TRUE(same_bits(a.collision_virial_sum(), b.collision_virial_sum()));
  expect_same(a.unwrapped_positions(), b.unwrapped_positions(), "position");
  System sa = fluid(a.size(), 0.3, 1), sb = sa;  // same tags 0..n-1 as the engines'
  a.write_to(sa);
  b.write_to(sb);
  expect_same(sa.particles.v, sb.particles.v, "velocity");
}

std::vector<unsigned char> saved(const HardSphereMD& md) {
  ByteWriter w;
  md.save_state(w);
  return w.bytes();
}

}  // namespace

TEST(EventCheckpoint, SpheresContinueBitForBitAfterLoading) {
  const System start = fluid(256, 0.25, 11);
  HardSphereMD reference(start);
  reference.run_collisions(3000);  // mid-run: a busy queue, positions of many t_last
  reference.reset_statistics();
  reference.run_collisions(500);
  const std::vector<unsigned char> state = saved(reference);

  HardSphereMD resumed(start);  // a fresh engine from the same input, as on --resume
  ByteReader in(state);
  resumed.load_state(in);
  EXPECT_TRUE(in.at_end());
  expect_same_spheres(reference, resumed);
  // Saving the loaded engine gives the same bytes: nothing is lost or re-predicted.
  EXPECT_EQ(saved(resumed), state);

  reference.run_collisions(5000);
  resumed.run_collisions(5000);
  expect_same_spheres(reference, resumed);
  reference.run_until(reference.time() + 0.37);
  resumed.run_until(resumed.time() + 0.37);
  expect_same_spheres(reference, resumed);
}

TEST(EventCheckpoint, CubesContinueBitForBitAfterLoading) {
  LatticeStartParams p;
  p.bodies_per_axis = 4;
  p.packing_fraction = 0.3;
  p.seed = 5;
  HardPolyhedronMD reference = HardPolyhedronMD::cube_lattice(1.0, p);
  reference.run_collisions(700);
  ByteWriter w;
  reference.save_state(w);

  HardPolyhedronMD resumed = HardPolyhedronMD::cube_lattice(1.0, p);
  ByteReader in(w.bytes());
  resumed.load_state(in);
  EXPECT_TRUE(in.at_end());
  for (int round = 0; round < 2; ++round) {
    reference.run_collisions(800);
    resumed.run_collisions(800);
    SCOPED_TRACE(round);
    EXPECT_TRUE(same_bits(reference.time(), resumed.time()));
    EXPECT_EQ(reference.total_collisions(), resumed.total_collisions());
    EXPECT_EQ(reference.cell_crossings(), resumed.cell_crossings());
    EXPECT_EQ(reference.rechecks(), resumed.rechecks());
    EXPECT_EQ(reference.prediction_iterations(), resumed.prediction_iterations());
    EXPECT_TRUE(same_bits(reference.collision_virial_sum(), resumed.collision_virial_sum()));
    expect_same(reference.unwrapped_positions(), resumed.unwrapped_positions(), "position");
    expect_same(reference.velocities(), resumed.velocities(), "velocity");
    expect_same(reference.angular_velocities(), resumed.angular_velocities(), "spin");
    const std::vector<Quat> qa = reference.orientations(), qb = resumed.orientations();
    for (std::size_t i = 0; i < qa.size(); ++i)
      ASSERT_TRUE(same_bits(qa[i].w, qb[i].w) && same_bits(qa[i].x, qb[i].x) &&
                  same_bits(qa[i].y, qb[i].y) && same_bits(qa[i].z, qb[i].z))
          << "orientation of body " << i;
  }
}

TEST(EventCheckpoint, MismatchedOrBrokenStatesAreRefused) {
  HardSphereMD md(fluid(128, 0.3, 2));
  md.run_collisions(200);
  const std::vector<unsigned char> state = saved(md);
  auto message = [](auto& engine, const std::vector<unsigned char>& bytes) -> std::string {
    try {
      ByteReader in(bytes);
      engine.load_state(in);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  HardSphereMD fewer(fluid(100, 0.3, 2));
  EXPECT_NE(message(fewer, state).find("holds 128 spheres, the input 100"), std::string::npos);
  HardSphereMD other_box(fluid(128, 0.25, 2));
  EXPECT_NE(message(other_box, state).find("box"), std::string::npos) << message(other_box, state);
  HardSphereOptions one_cell;
  one_cell.max_cells_per_axis = 1;
  HardSphereMD other_options(fluid(128, 0.3, 2), one_cell);
  EXPECT_NE(message(other_options, state).find("max_cells_per_axis"), std::string::npos);

  LatticeStartParams p;
  p.bodies_per_axis = 3;
  HardPolyhedronMD cubes = HardPolyhedronMD::cube_lattice(1.0, p);
  EXPECT_NE(message(cubes, state).find("hard-polyhedron"), std::string::npos);
  ByteWriter w;
  cubes.save_state(w);
  EXPECT_NE(message(md, w.bytes()).find("hard-sphere"), std::string::npos);
  HardPolyhedronMD bigger = HardPolyhedronMD::cube_lattice(1.1, p);
  EXPECT_NE(message(bigger, w.bytes()).find("box"), std::string::npos);

  std::vector<unsigned char> cut(state.begin(), state.begin() + state.size() / 2);
  HardSphereMD same(fluid(128, 0.3, 2));
  EXPECT_NE(message(same, cut).find("ends early"), std::string::npos);
  // A refused state leaves the engine as it was: it still runs.
  EXPECT_NO_THROW(same.run_collisions(100));
}
