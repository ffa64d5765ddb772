#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/io/extxyz.hpp"

using namespace mesopart;
namespace fs = std::filesystem;

namespace {

using testing_io::ScratchDir;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

/// Random doubles of every size (so the shortest-repr writer is exercised on long mantissas,
/// tiny and huge exponents, negative zero), one bounded axis and non-zero origin.
System sample_system(int n, std::uint64_t step) {
  System s;
  s.box = Box({-2.5, 0.0, -4.0}, {7.5, 12.25, 4.0}, {true, true, false});
  s.species.add({"A", 1.0, 0.5});
  s.species.add({"Big_grain", 8.0, 1.0});
  s.step = step;
  s.time = 0.005 * static_cast<double>(step) + 1e-13;
  CounterRng rng(11, StreamId::lattice_jitter, step);
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  for (int i = 0; i < n; ++i) {
    const Vec3 x{u(-2.5, 7.5), u(0.0, 12.25), u(-4.0, 4.0)};
    const Vec3 v{u(-1, 1) * 1e-200, u(-1, 1) * 1e150, i == 0 ? -0.0 : u(-5, 5)};
    const std::size_t k = s.particles.add(x, v, u(0.1, 10), u(0.1, 1), i % 2, 3 * i + 1);
    s.particles.image[k] = {i, -i, 0};
  }
  return s;
}

std::string frame_text(const System& s) {
  std::ostringstream out;
  write_extxyz_frame(out, s);
  return out.str();
}

void expect_frame_matches(const Frame& frame, const System& s) {
  EXPECT_EQ(frame.box.lo(), s.box.lo());
  EXPECT_EQ(frame.box.hi(), s.box.hi());
  EXPECT_EQ(frame.box.periodic(), s.box.periodic());
  EXPECT_EQ(frame.step, s.step);
  EXPECT_TRUE(same_bits(frame.time, s.time));
  ASSERT_TRUE(frame.has_id && frame.has_velocity && frame.has_radius && frame.has_mass &&
              frame.has_image);
  const ParticleData& p = s.particles;
  ASSERT_EQ(frame.x.size(), p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(frame.id[i], p.tag[i]);
    EXPECT_EQ(frame.species[i], s.species[p.species[i]].name);
    EXPECT_TRUE(same_bits(frame.x[i], p.x[i]));
    EXPECT_TRUE(same_bits(frame.v[i], p.v[i]));
    EXPECT_TRUE(same_bits(frame.radius[i], p.radius[i]));
    EXPECT_TRUE(same_bits(frame.mass[i], p.mass[i]));
    EXPECT_EQ(frame.image[i], p.image[i]);
  }
}

/// Reads every frame of `path`, expects an Error on the way, and checks where() and message.
void expect_read_error(const std::string& path, std::size_t line, const std::string& needle) {
  ExtxyzReader reader(path);
  Frame frame;
  try {
    while (reader.next(frame)) {
    }
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path + ":" + std::to_string(line)) << e.what();
    EXPECT_NE(e.message().find(needle), std::string::npos)
        << "message '" << e.message() << "' lacks '" << needle << "'";
    return;
  }
  ADD_FAILURE() << "expected an Error containing '" << needle << "'";
}

const std::string kHeader =
    "Lattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"\n";

}  // namespace

TEST(Extxyz, HeaderLineFollowsExtxyzConventions) {
  System s;
  s.box = Box({-1, 0, 2}, {1, 3, 6.5}, {true, true, false});
  s.species.add({"Ar", 1.0, 0.5});
  s.step = 40;
  s.time = 0.2;
  s.particles.add({0.25, 1.5, 3.0}, {0.1, -0.2, 0.0}, 39.948, 0.5, 0, 7);
  s.particles.image[0] = {1, 0, -2};
  EXPECT_EQ(frame_text(s),
            "1\n"
            "Lattice=\"2 0 0 0 3 0 0 0 4.5\" Origin=\"-1 0 2\" "
            "Properties=id:I:1:species:S:1:pos:R:3:velo:R:3:radius:R:1:mass:R:1:image:I:3:"
            "species_name:S:1 Time=0.2 Step=40 pbc=\"T T F\"\n"
            "7 Ar 0.25 1.5 3 0.1 -0.2 0 0.5 39.948 1 0 -2 Ar\n");
}

TEST(Extxyz, WriteReadRoundTripIsBitExact) {
  ScratchDir dir;
  const System s = sample_system(200, 12);
  const std::string path = dir.write("traj.xyz", frame_text(s));
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  expect_frame_matches(frame, s);
  EXPECT_FALSE(reader.next(frame));
}

TEST(Extxyz, GhostsAreNotWritten) {
  System s = sample_system(5, 0);
  s.particles.add_ghost(0, {1, 0, 0}, s.box);
  const std::string text = frame_text(s);
  EXPECT_EQ(text.substr(0, 2), "5\n");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 7);
}

TEST(Extxyz, MultipleFramesReadInOrder) {
  ScratchDir dir;
  const System a = sample_system(3, 0), b = sample_system(0, 100), c = sample_system(7, 200);
  const std::string path =
      dir.write("multi.xyz", frame_text(a) + frame_text(b) + frame_text(c) + "\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  expect_frame_matches(frame, a);
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.step, 100u);
  EXPECT_TRUE(frame.x.empty());
  ASSERT_TRUE(reader.next(frame));
  expect_frame_matches(frame, c);
  EXPECT_FALSE(reader.next(frame));  // the trailing blank line is not a frame
}

TEST(Extxyz, AnyColumnOrderOptionalColumnsAndDefaults) {
  ScratchDir dir;
  const std::string path = dir.write(
      "ase.xyz",
      "2\n"
      "Properties=pos:R:3:charge:R:1:fixed:L:1:element:S:1:tag:I:1:velo:R:3 "
      "Lattice=\"4.0 0.0 0.0 0.0 5.0 0.0 0.0 0.0 6.0\" energy=-1.5 comment=\"two atoms\"\r\n"
      "1.0 2.0 3.0   0.5  T  Cu  4  0.1 0.2 0.3\r\n"
      "+1.5e0 -2 3e-1 -0.5 F Zn -4 -1 -2 -3\r\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.box.lo(), (Vec3{0, 0, 0}));  // Origin missing -> 0
  EXPECT_EQ(frame.box.hi(), (Vec3{4, 5, 6}));
  EXPECT_TRUE(frame.box.periodic(0) && frame.box.periodic(1) && frame.box.periodic(2));
  EXPECT_EQ(frame.step, 0u);
  EXPECT_FALSE(frame.has_id || frame.has_mass || frame.has_radius || frame.has_image);
  EXPECT_TRUE(frame.id.empty() && frame.mass.empty());
  ASSERT_TRUE(frame.has_velocity);
  EXPECT_EQ(frame.species, (std::vector<std::string>{"Cu", "Zn"}));
  EXPECT_EQ(frame.x[1], (Vec3{1.5, -2, 0.3}));
  EXPECT_EQ(frame.v[0], (Vec3{0.1, 0.2, 0.3}));
  EXPECT_FALSE(reader.next(frame));
}

TEST(Extxyz, OvitoStyleQuotedPropertiesNumericTypeAndMapShift) {
  ScratchDir dir;
  const std::string path =
      dir.write("ovito.xyz",
                "1\n"
                "Lattice=\"2 0 0 0 2 0 0 0 2\" Origin=\"-1 -1 -1\" pbc=\"1 1 0\" "
                "Properties=\"type:I:1:pos:R:3:map_shift:I:3:omega:R:3\" Timestep=5\n"
                "2 0.5 -0.5 0.25 1 -2 0 0 0 1\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.species[0], "2");
  EXPECT_EQ(frame.box.lo(), (Vec3{-1, -1, -1}));
  EXPECT_EQ(frame.box.hi(), (Vec3{1, 1, 1}));
  EXPECT_TRUE(frame.box.periodic(1));
  EXPECT_FALSE(frame.box.periodic(2));
  ASSERT_TRUE(frame.has_image);
  EXPECT_EQ(frame.image[0], (Image{1, -2, 0}));
}

TEST(Extxyz, MissingPropertiesMeansSpeciesAndPos) {
  ScratchDir dir;
  const std::string path =
      dir.write("plain.xyz", "1\nLattice=\"3 0 0 0 3 0 0 0 3\" pbc=\"F T F\"\nH 0.5 1.0 1.5\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.species[0], "H");
  EXPECT_EQ(frame.x[0], (Vec3{0.5, 1.0, 1.5}));
  EXPECT_FALSE(frame.box.periodic(0));
  EXPECT_TRUE(frame.box.periodic(1));
  EXPECT_FALSE(frame.box.periodic(2));
}

TEST(Extxyz, WrongColumnCountNamesLineAndProperties) {
  ScratchDir dir;
  // Frame 1 is fine (lines 1-3); in frame 2 the second atom (line 7) lacks two fields.
  const std::string path = dir.write(
      "traj.xyz", "1\n" + kHeader + "A 1 2 3\n" + "2\n" + kHeader + "A 1 2 3\n" + "A 1\n");
  expect_read_error(path, 7, "expected 4 columns (Properties=species:S:1:pos:R:3), found 2");
}

TEST(Extxyz, WrittenFileColumnCountMessage) {
  ScratchDir dir;
  std::string text = frame_text(sample_system(3, 0));
  const auto line4 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;
  text.erase(text.rfind(' ', text.find('\n', line4)), std::string::npos);  // cut line 4's tail
  text += "\n";
  const std::string path = dir.write("cut.xyz", text);
  expect_read_error(path, 4,
                    "expected 14 columns (Properties=id:I:1:species:S:1:pos:R:3:velo:R:3:radius:R:"
                    "1:mass:R:1:image:I:3:species_name:S:1), found 13");
}

TEST(Extxyz, BadNumberNamesColumn) {
  ScratchDir dir;
  const std::string path = dir.write("bad.xyz", "2\n" + kHeader + "A 1 2 3\nA 1 2x 3\n");
  expect_read_error(path, 4, "column 'pos' (field 3 of 4): cannot read '2x' as a real number");
}

TEST(Extxyz, BadIntegerInIdColumn) {
  ScratchDir dir;
  const std::string path = dir.write(
      "bad_id.xyz",
      "1\nLattice=\"3 0 0 0 3 0 0 0 3\" Properties=id:I:1:species:S:1:pos:R:3\n1.5 A 0 0 0\n");
  expect_read_error(path, 3, "column 'id' (field 1 of 5): cannot read '1.5' as an integer");
}

TEST(Extxyz, MissingLattice) {
  ScratchDir dir;
  const std::string path = dir.write(
      "nolattice.xyz", "1\n" + kHeader + "A 1 2 3\n1\nProperties=species:S:1:pos:R:3\nA 0 0 0\n");
  expect_read_error(path, 5, "no Lattice key");
}

TEST(Extxyz, PropertiesWithoutPos) {
  ScratchDir dir;
  const std::string path = dir.write(
      "nopos.xyz", "1\nLattice=\"3 0 0 0 3 0 0 0 3\" Properties=species:S:1:velo:R:3\nA 0 0 0\n");
  expect_read_error(path, 2, "no 'pos' column");
}

TEST(Extxyz, PropertiesWithoutSpecies) {
  ScratchDir dir;
  const std::string path =
      dir.write("nospecies.xyz", "1\nLattice=\"3 0 0 0 3 0 0 0 3\" Properties=pos:R:3\n0 0 0\n");
  expect_read_error(path, 2, "no 'species' column");
}

TEST(Extxyz, TruncatedFrame) {
  ScratchDir dir;
  const std::string path = dir.write("short.xyz", "3\n" + kHeader + "A 1 2 3\nA 1 2 3\n");
  expect_read_error(path, 5, "file ends after 2 of the 3 atom lines");
}

TEST(Extxyz, TruncatedAfterCount) {
  ScratchDir dir;
  const std::string path = dir.write("count_only.xyz", "1\n" + kHeader + "A 1 2 3\n4\n");
  expect_read_error(path, 5, "comment line");
}

TEST(Extxyz, BadAtomCount) {
  ScratchDir dir;
  const std::string path = dir.write("count.xyz", "1\n" + kHeader + "A 1 2 3\nthree\n");
  expect_read_error(path, 4, "expected the number of atoms");
}

TEST(Extxyz, MalformedHeaderValues) {
  ScratchDir dir;
  struct Case {
    std::string comment, needle;
  };
  const Case cases[] = {
      {"Lattice=\"3 0 0 0 3 0 0 0\" Properties=species:S:1:pos:R:3",
       "Lattice: expected 9 numbers, found 8"},
      {"Lattice=\"3 0 0 0.5 3 0 0 0 3\"", "only orthorhombic"},
      {"Lattice=\"3 0 0 0 -3 0 0 0 3\"", "the y length is -3"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" pbc=\"T X T\"", "pbc: cannot read 'X'"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" Origin=\"1 2\"", "Origin: expected 3 numbers"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" Step=ten", "Step: cannot read 'ten'"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" Properties=species:S:1:pos:X:3", "type 'X'"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" Properties=species:S:1:pos:R", "name:type:ncols triples"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" Properties=species:S:1:pos:R:2", "'pos' must be R:3"},
      {"Lattice=\"3 0 0 0 3 0 0 0 3\" comment=\"open", "unterminated quote"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.comment);
    expect_read_error(dir.write("h.xyz", "1\n" + c.comment + "\nA 0 0 0\n"), 2, c.needle);
  }
}

TEST(Extxyz, SystemFromFrameRoundTrip) {
  ScratchDir dir;
  const System s = sample_system(40, 3);
  const std::string path = dir.write("traj.xyz", frame_text(s));
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  SpeciesTable table;
  table.add({"Big_grain", 99.0, 9.0});  // known names keep their index; frame values win
  const System back = system_from_frame(frame, table);
  ASSERT_EQ(table.size(), 2);
  EXPECT_EQ(table[1].name, "A");  // unknown name added
  EXPECT_EQ(back.species.size(), 2);
  EXPECT_EQ(back.step, 3u);
  EXPECT_EQ(back.box.hi(), s.box.hi());
  const ParticleData& p = s.particles;
  const ParticleData& q = back.particles;
  ASSERT_EQ(q.n_local(), p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    EXPECT_TRUE(same_bits(q.x[i], p.x[i]));
    EXPECT_TRUE(same_bits(q.v[i], p.v[i]));
    EXPECT_EQ(q.mass[i], p.mass[i]);
    EXPECT_EQ(q.radius[i], p.radius[i]);
    EXPECT_EQ(q.tag[i], p.tag[i]);
    EXPECT_EQ(q.image[i], p.image[i]);
    EXPECT_EQ(back.species[q.species[i]].name, s.species[p.species[i]].name);
  }
}

TEST(Extxyz, SystemFromFrameDefaultsAndWrapping) {
  Frame frame;
  frame.box = Box({0, 0, 0}, {10, 10, 10}, {true, true, false});
  frame.species = {"B", "C", "B"};
  frame.x = {{1, 2, 3}, {12.5, -1, 4}, {9, 9, 9}};
  SpeciesTable table;
  table.add({"B", 2.0, 0.7});
  const System s = system_from_frame(frame, table);
  ASSERT_EQ(s.particles.n_local(), 3u);
  EXPECT_EQ(s.particles.tag, (std::vector<std::int64_t>{0, 1, 2}));  // no id -> 0..N-1
  EXPECT_EQ(s.particles.mass[0], 2.0);                               // species default
  EXPECT_EQ(s.particles.radius[2], 0.7);
  EXPECT_EQ(s.particles.species[1], 1);
  EXPECT_EQ(s.species[1].name, "C");
  EXPECT_EQ(s.particles.mass[1], Species{}.mass);
  // Outside the periodic box: wrapped in, crossing counted, unwrapped position kept.
  EXPECT_EQ(s.particles.x[1], (Vec3{2.5, 9, 4}));
  EXPECT_EQ(s.particles.image[1], (Image{1, -1, 0}));

  frame.has_id = true;
  frame.id = {5, 6, 5};
  EXPECT_THROW(system_from_frame(frame, table), Error);  // duplicate id
}

TEST(Extxyz, RefusesSpeciesNameWithSpace) {
  System s;
  s.species.add({"big grain", 1, 1});
  std::ostringstream out;
  EXPECT_THROW(write_extxyz_frame(out, s), Error);
}

TEST(Extxyz, MissingFile) {
  EXPECT_THROW(ExtxyzReader("/nonexistent/dir/traj.xyz"), Error);
}

// ---------------------------------------------------------------------------------------------
// Element symbols for ASE, the species_name column, omega, orientation and momenta

TEST(Extxyz, SpeciesColumnHoldsElementsAndNamesGoToTheirOwnColumn) {
  System s;
  s.box = Box({0, 0, 0}, {4, 4, 4}, {true, true, true});
  s.species.add({"grain", 1.0, 0.5});
  Species wall{"wall", 2.0, 0.5};
  wall.element = "Fe";
  s.species.add(wall);
  s.species.add({"Si", 1.0, 0.5});
  s.particles.add({1, 1, 1}, {}, 1.0, 0.5, 0, 0);
  s.particles.add({2, 2, 2}, {}, 2.0, 0.5, 1, 1);
  s.particles.add({3, 3, 3}, {}, 1.0, 0.5, 2, 2);
  const std::string text = frame_text(s);
  // grain: not a symbol, so the lightest free element (H); wall: its element; Si: its name.
  EXPECT_NE(text.find("\n0 H 1 1 1 0 0 0 0.5 1 0 0 0 grain\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n1 Fe 2 2 2 0 0 0 0.5 2 0 0 0 wall\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n2 Si 3 3 3 0 0 0 0.5 1 0 0 0 Si\n"), std::string::npos) << text;

  // Read back, the species are the names (not the elements).
  ScratchDir dir;
  ExtxyzReader reader(dir.write("named.xyz", text));
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_TRUE(frame.has_species_name);
  EXPECT_EQ(frame.species, (std::vector<std::string>{"grain", "wall", "Si"}));
  EXPECT_TRUE(frame.other_columns.empty());
  SpeciesTable table = s.species;
  const System back = system_from_frame(frame, table);
  EXPECT_EQ(table.size(), 3);
  EXPECT_EQ(back.particles.species, (std::vector<int>{0, 1, 2}));
}

TEST(Extxyz, ElementFileWithoutNamesFindsTheSpeciesOfThatElement) {
  // An ASE-written file has only the species (element) column.
  ScratchDir dir;
  const std::string path = dir.write(
      "ase.xyz", "3\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3 pbc=\"T T T\"\n"
                 "H 1 1 1\nHe 2 2 2\nH 3 3 3\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_FALSE(frame.has_species_name);
  SpeciesTable table;
  table.add({"small", 1.0, 0.5});  // derived element H
  table.add({"large", 1.0, 0.7});  // derived element He
  const System s = system_from_frame(frame, table);
  EXPECT_EQ(table.size(), 2);
  EXPECT_EQ(s.particles.species, (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(s.particles.radius[1], 0.7);
}

TEST(Extxyz, OmegaIsWrittenWhenAskedAndReadBack) {
  System s = sample_system(30, 2);
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    s.particles.omega[i] = {0.5 * static_cast<double>(i), -1e-17, 3.25e8};
  ExtxyzColumns columns = default_extxyz_columns(s);
  EXPECT_FALSE(columns.omega);  // no bodies, nothing asked
  columns.omega = true;
  std::ostringstream out;
  write_extxyz_frame(out, s, columns);
  EXPECT_NE(out.str().find(":image:I:3:omega:R:3:species_name:S:1 "), std::string::npos);
  ScratchDir dir;
  ExtxyzReader reader(dir.write("spin.xyz", out.str()));
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  expect_frame_matches(frame, s);
  ASSERT_TRUE(frame.has_omega);
  SpeciesTable table = s.species;
  const System back = system_from_frame(frame, table);
  for (std::size_t i = 0; i < s.particles.n_local(); ++i)
    EXPECT_TRUE(same_bits(back.particles.omega[i], s.particles.omega[i])) << i;

  // Without the column, a file starts every particle at rest.
  ExtxyzReader plain(dir.write("plain.xyz", frame_text(s)));
  ASSERT_TRUE(plain.next(frame));
  EXPECT_FALSE(frame.has_omega);
  const System still = system_from_frame(frame, table);
  EXPECT_EQ(still.particles.omega[3], (Vec3{}));
}

TEST(Extxyz, RigidBodyMembersCarryTheBodyOrientationAsXyzw) {
  System s;
  s.box = Box({0, 0, 0}, {5, 5, 5}, {true, true, true});
  s.species.add({"bead", 1.0, 0.5});
  s.particles.add({1, 1, 1}, {}, 1.0, 0.5, 0, 0);
  s.particles.add({2, 1, 1}, {}, 1.0, 0.5, 0, 1);
  s.particles.add({4, 4, 4}, {}, 1.0, 0.5, 0, 2);  // free
  s.particles.body = {0, 0, -1};
  s.particles.omega[0] = s.particles.omega[1] = {0, 0, 2};
  s.bodies.com = {{1.5, 1, 1}};
  s.bodies.orientation = {Quat{0.5, 0.5, -0.5, 0.5}};
  const std::string text = frame_text(s);
  EXPECT_NE(text.find(":image:I:3:body:I:1:omega:R:3:orientation:R:4:species_name:S:1 "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n1 H 2 1 1 0 0 0 0.5 1 0 0 0 0 0 0 2 0.5 -0.5 0.5 0.5 bead\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n2 H 4 4 4 0 0 0 0.5 1 0 0 0 -1 0 0 0 0 0 0 1 bead\n"), std::string::npos)
      << text;
  // The orientation column is not state a file start keeps: it is reported as unused. The
  // body column is read (for the fibre analyses of a trajectory); config.cpp's check of a file
  // start still refuses it (tests/cli/cli_errors.sh).
  ScratchDir dir;
  ExtxyzReader reader(dir.write("bodies.xyz", text));
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.other_columns, (std::vector<std::string>{"orientation"}));
  ASSERT_TRUE(frame.has_body);
  EXPECT_EQ(frame.body, (std::vector<std::int64_t>{0, 0, -1}));
  EXPECT_EQ(frame.where, (dir.path() / "bodies.xyz").string() + ":2");
}

TEST(Extxyz, MomentaBecomeVelocitiesOverTheMass) {
  ScratchDir dir;
  // As ASE writes atoms with set_masses and set_momenta (or set_velocities).
  const std::string path = dir.write(
      "ase_momenta.xyz",
      "2\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=species:S:1:pos:R:3:masses:R:1:momenta:R:3 "
      "pbc=\"T T T\"\n"
      "Ar 1 1 1 2.0 1.0 -2.0 0.5\nAr 2 2 2 4.0 4.0 0.0 -8.0\n");
  ExtxyzReader reader(path);
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  ASSERT_TRUE(frame.has_momenta);
  SpeciesTable table;
  table.add({"Ar", 1.0, 0.5});
  System s = system_from_frame(frame, table);
  EXPECT_EQ(s.particles.v[0], (Vec3{0.5, -1.0, 0.25}));
  EXPECT_EQ(s.particles.v[1], (Vec3{1.0, 0.0, -2.0}));
  EXPECT_EQ(s.particles.mass[1], 4.0);

  // Without masses, the species mass divides.
  frame.has_mass = false;
  frame.mass.clear();
  table[0].mass = 0.5;
  s = system_from_frame(frame, table);
  EXPECT_EQ(s.particles.v[0], (Vec3{2.0, -4.0, 1.0}));

  // velo and momenta that disagree are refused, naming the file.
  frame.has_velocity = true;
  frame.v = {{2.0, -4.0, 1.0}, {8.0, 0.0, -15.0}};  // the second should be (8, 0, -16)
  try {
    system_from_frame(frame, table);
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path + ":2");
    EXPECT_NE(e.message().find("momenta"), std::string::npos) << e.what();
  }
  frame.v[1] = {8.0, 0.0, -16.0};
  EXPECT_EQ(system_from_frame(frame, table).particles.v[1], (Vec3{8.0, 0.0, -16.0}));
}

TEST(Extxyz, RefusesElementWithSpace) {
  System s;
  s.species.add({"A", 1, 1});
  ExtxyzColumns columns;
  columns.elements = {"H e"};
  std::ostringstream out;
  EXPECT_THROW(write_extxyz_frame(out, s, columns), Error);
}
