#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/system_state.hpp"

using namespace mesopart;
namespace fs = std::filesystem;

namespace {

/// A System whose every field holds a distinct, non-round value, with a bounded axis, ghosts
/// and a particle order different from tag order.
System sample_system() {
  System s;
  s.box = Box({-1.25, 0.1, 3.0}, {4.75, 6.3, 9.7}, {true, false, true});
  s.species.add({"grain", 2.5, 0.55});
  s.species.add({"small grain", 0.3, 0.1 + 0.2});
  s.seed = 0x9e3779b97f4a7c15ull;
  s.step = 123456789012ull;
  s.time = 0.1 + 0.2;
  s.dt = 1.0 / 3.0;
  s.constrained_dof = 0;
  CounterRng rng(5, StreamId::lattice_jitter, 0);
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  const auto vec = [&] { return Vec3{u(-3, 3), u(-3, 3), u(-3, 3)}; };
  for (int i = 0; i < 50; ++i) {
    const Vec3 x{u(-1.25, 4.75), u(0.1, 6.3), u(3.0, 9.7)};
    const std::size_t k = s.particles.add(x, vec(), u(0.5, 2), u(0.1, 0.6), i % 2, 1000 - 7 * i);
    s.particles.f[k] = vec();
    s.particles.omega[k] = vec();
    s.particles.torque[k] = vec();
    s.particles.image[k] = {i - 25, 0, -3 * i};
  }
  s.particles.add_ghost(3, {1, 0, 0}, s.box);
  s.particles.add_ghost(7, {0, 0, -1}, s.box);
  return s;
}

/// Bit-exact equality of doubles (== would call -0.0 equal to 0.0 and fail on NaN).
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

void expect_same_state(const System& a, const System& b) {
  EXPECT_EQ(a.box.lo(), b.box.lo());
  EXPECT_EQ(a.box.hi(), b.box.hi());
  EXPECT_EQ(a.box.periodic(), b.box.periodic());
  ASSERT_EQ(a.species.size(), b.species.size());
  for (int k = 0; k < a.species.size(); ++k) {
    EXPECT_EQ(a.species[k].name, b.species[k].name);
    EXPECT_EQ(a.species[k].mass, b.species[k].mass);
    EXPECT_EQ(a.species[k].radius, b.species[k].radius);
  }
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_EQ(a.constrained_dof, b.constrained_dof);
  const ParticleData& p = a.particles;
  const ParticleData& q = b.particles;
  ASSERT_EQ(p.n_local(), q.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_TRUE(same_bits(p.x[i], q.x[i]));
    EXPECT_TRUE(same_bits(p.v[i], q.v[i]));
    EXPECT_TRUE(same_bits(p.f[i], q.f[i]));
    EXPECT_TRUE(same_bits(p.omega[i], q.omega[i]));
    EXPECT_TRUE(same_bits(p.torque[i], q.torque[i]));
    EXPECT_TRUE(same_bits(p.mass[i], q.mass[i]));
    EXPECT_TRUE(same_bits(p.radius[i], q.radius[i]));
    EXPECT_EQ(p.species[i], q.species[i]);
    EXPECT_EQ(p.tag[i], q.tag[i]);
    EXPECT_EQ(p.image[i], q.image[i]);
  }
}

}  // namespace

TEST(SystemState, RoundTripIsBitExactAndDropsGhosts) {
  const System original = sample_system();
  ASSERT_EQ(original.particles.n_ghost(), 2u);
  ByteWriter out;
  save_system(out, original);

  System loaded;  // holds other content that load must replace, ghosts included
  loaded.species = original.species;  // structure: the input rebuilds it
  loaded.dt = 0.25;                   // run control: the input's stays
  loaded.particles.add({0.5, 0.5, 0.5}, {}, 1, 0.1, 0, 0);
  loaded.particles.add_ghost(0, {1, 1, 1}, loaded.box);
  ByteReader in(out.bytes());
  const double saved_dt = load_system(in, loaded);
  EXPECT_TRUE(in.at_end());
  EXPECT_TRUE(same_bits(saved_dt, original.dt));
  EXPECT_EQ(loaded.dt, 0.25);
  EXPECT_EQ(loaded.particles.n_ghost(), 0u);
  EXPECT_TRUE(loaded.particles.ghost_source.empty());
  EXPECT_EQ(loaded.particles.n_local(), 50u);
  expect_same_state(original, loaded);
  // Spot checks against the literal values, in case both sides were wrong the same way.
  EXPECT_EQ(loaded.particles.tag[49], 1000 - 7 * 49);
  EXPECT_EQ(loaded.particles.image[49], (Image{24, 0, -147}));
  EXPECT_FALSE(loaded.box.periodic(1));
  EXPECT_EQ(loaded.time, 0.1 + 0.2);
  EXPECT_EQ(loaded.species[1].name, "small grain");
}

TEST(SystemState, RoundTripThroughCheckpointFile) {
  const fs::path path =
      fs::temp_directory_path() / ("mesopart_io_system_" + std::to_string(::getpid()) + ".ckpt");
  const System original = sample_system();
  ByteWriter out;
  save_system(out, original);
  write_checkpoint(path.string(), out.bytes());
  const std::vector<unsigned char> payload = read_checkpoint(path.string());
  fs::remove(path);
  ByteReader in(payload);
  System loaded;
  loaded.species = original.species;
  load_system(in, loaded);
  expect_same_state(original, loaded);
}

// Issue 13: the species table is structure. Loading used to replace it with the checkpoint's
// names, masses and radii only, so a frozen substrate (and a lid's prescribed motion) was lost
// on resume.
TEST(SystemState, KeepsTheInputsSpeciesAndRefusesAnIndexItDoesNotHave) {
  const System original = sample_system();
  ByteWriter out;
  save_system(out, original);
  System loaded;
  loaded.species = original.species;
  loaded.species[1].frozen = true;
  loaded.species[1].move_velocity = {0, 0, -0.5};
  loaded.species[1].move_start = 0.02;
  ByteReader in(out.bytes());
  load_system(in, loaded);
  EXPECT_TRUE(loaded.species[1].frozen);
  EXPECT_EQ(loaded.species[1].move_velocity, (Vec3{0, 0, -0.5}));
  EXPECT_EQ(loaded.species[1].move_start, 0.02);
  EXPECT_EQ(loaded.particles.n_local(), 50u);

  // An input with one species cannot hold the checkpoint's particles of species 1.
  System one_species;
  one_species.species.add({"grain", 2.5, 0.55});
  one_species.step = 5;
  ByteReader again(out.bytes());
  try {
    load_system(again, one_species);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("has species index 1, but the input defines 1 species"),
              std::string::npos)
        << e.message();
  }
  EXPECT_EQ(one_species.step, 5u);
  EXPECT_EQ(one_species.particles.n_local(), 0u);
}

TEST(SystemState, TruncatedPayloadThrowsAndLeavesSystemUntouched) {
  ByteWriter out;
  save_system(out, sample_system());
  std::vector<unsigned char> bytes = out.bytes();
  bytes.resize(bytes.size() - 8);
  System target;
  target.step = 77;
  ByteReader in(bytes);
  EXPECT_THROW(load_system(in, target), Error);
  EXPECT_EQ(target.step, 77u);
  EXPECT_EQ(target.particles.n_local(), 0u);
}

TEST(SystemState, RejectsForeignSection) {
  ByteWriter out;
  out.put<std::uint32_t>(12345);
  out.put<double>(1.0);
  System target;
  ByteReader in(out.bytes());
  try {
    load_system(in, target);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("System section"), std::string::npos) << e.what();
  }
}
