// The errors that inputs found by the fuzz targets (tests/fuzz, docs/testing.md) now get: each
// once reached undefined behaviour or a crash; the files themselves are replayed by unit_fuzz.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/system_state.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"

using namespace mesopart;

namespace {

using testing_io::ScratchDir;

/// Reads `text` as an extxyz file and builds a System from each frame; returns the Error.
Error extxyz_error(const std::string& text) {
  ScratchDir dir;
  ExtxyzReader reader(dir.write("finding.xyz", text));
  Frame frame;
  try {
    while (reader.next(frame)) {
      SpeciesTable species;
      system_from_frame(frame, species);
    }
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected an Error";
  return Error("");
}

const std::string kHeader = "1\nLattice=\"2 0 0 0 2 0 0 0 2\" Properties=species:S:1:pos:R:3\n";

}  // namespace

// Box::wrap counted the crossings of a nan or inf coordinate as an int: undefined.
TEST(FuzzFindings, ExtxyzNonFinitePositionIsRefused) {
  for (const char* value : {"nan", "inf", "-inf"}) {
    SCOPED_TRACE(value);
    const Error e = extxyz_error(kHeader + "A 0 " + value + " 0\n");
    EXPECT_NE(e.message().find("column 'pos' (field 3 of 4): cannot read '" + std::string(value) +
                               "' as a finite coordinate"),
              std::string::npos)
        << e.what();
    EXPECT_NE(e.where().find("finding.xyz:3"), std::string::npos) << e.what();
  }
}

// 1e300 / L box lengths do not fit the 32-bit image counter that wrapping adds them to.
TEST(FuzzFindings, ExtxyzPositionBeyondImageCounterIsRefused) {
  const Error e = extxyz_error(kHeader + "A 1e300 0 0\n");
  EXPECT_NE(e.message().find("particle 0 of the frame is at x = 1e+300"), std::string::npos)
      << e.what();
  EXPECT_NE(e.message().find("more than its 32-bit image counter holds"), std::string::npos);
}

// An image column at the counter's limit plus the crossings of wrapping overflowed the int.
TEST(FuzzFindings, ExtxyzImagePlusWrapOverflowIsRefused) {
  const Error e = extxyz_error(
      "1\nLattice=\"2 0 0 0 2 0 0 0 2\" Properties=species:S:1:pos:R:3:image:I:3\n"
      "A 3 0 0 2147483647 0 0\n");
  EXPECT_NE(e.message().find("more than its 32-bit image counter holds"), std::string::npos)
      << e.what();
}

// In range the same frame still loads, wrapped, with its image counted.
TEST(FuzzFindings, ExtxyzImageNearTheLimitStillWraps) {
  ScratchDir dir;
  ExtxyzReader reader(dir.write(
      "ok.xyz", "1\nLattice=\"2 0 0 0 2 0 0 0 2\" Properties=species:S:1:pos:R:3:image:I:3\n"
                "A 3 0 0 2147483646 0 0\n"));
  Frame frame;
  ASSERT_TRUE(reader.next(frame));
  SpeciesTable species;
  const System s = system_from_frame(frame, species);
  EXPECT_DOUBLE_EQ(s.particles.x[0].x, 1.0);
  EXPECT_EQ(s.particles.image[0][0], 2147483647);
}

namespace {

System one_particle_system() {
  System s;
  s.box = Box({0, 0, 0}, {2, 2, 2});
  s.species.add({"A", 1.0, 0.5});
  s.particles.add({1, 1, 1}, {}, 1.0, 0.5, 0, 0);
  return s;
}

}  // namespace

// A checkpoint's nan position reached Box::wrap in the resumed set-up (a fuzz_checkpoint
// finding); 1e300 overflows the image counter the same way.
TEST(FuzzFindings, CheckpointPositionThatCannotBeWrappedIsRefused) {
  const System good = one_particle_system();
  for (const double value : {std::nan(""), HUGE_VAL, 1e300}) {
    SCOPED_TRACE(value);
    System bad = good;
    bad.particles.x[0].y = value;
    ByteWriter w;
    save_system(w, bad);
    System loaded = good;
    ByteReader r(w.bytes());
    try {
      load_system(r, loaded);
      ADD_FAILURE() << "expected an Error";
    } catch (const Error& e) {
      EXPECT_NE(e.message().find("particle 0 of the checkpoint is at y = "), std::string::npos)
          << e.what();
      EXPECT_NE(e.message().find("which no box wrapping can bring back"), std::string::npos);
    }
  }
  // In the box (and a little outside, as between list builds) it loads.
  System near = good;
  near.particles.x[0].y = 2.1;
  ByteWriter w;
  save_system(w, near);
  System loaded = good;
  ByteReader r(w.bytes());
  load_system(r, loaded);
  EXPECT_EQ(loaded.particles.x[0].y, 2.1);
}

// The neighbour list's reference positions are wrapped by a resumed set-up too.
TEST(FuzzFindings, CheckpointNeighbourReferencePositionThatCannotBeWrappedIsRefused) {
  for (const double value : {std::nan(""), 1e300}) {
    SCOPED_TRACE(value);
    ByteWriter w;  // NeighborList::save_state's layout: builds, box lengths, positions
    w.put<std::uint64_t>(3);
    w.put(Vec3{2, 2, 2});
    w.put_vector(std::vector<Vec3>{{1, 1, 1}, {1, value, 1}});
    NeighborList list;
    ByteReader r(w.bytes());
    EXPECT_THROW(list.load_state(r), Error);
  }
  ByteWriter w;
  w.put<std::uint64_t>(3);
  w.put(Vec3{2, 2, 2});
  w.put_vector(std::vector<Vec3>{{1, 1, 1}, {1, 2.1, 1}});
  NeighborList list;
  ByteReader r(w.bytes());
  list.load_state(r);
  EXPECT_EQ(list.builds(), 3u);
}
