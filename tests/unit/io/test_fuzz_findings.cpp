// The errors that inputs found by the fuzz targets (tests/fuzz, docs/testing.md) now get: each
// once reached undefined behaviour or a crash; the files themselves are replayed by unit_fuzz.
#include <gtest/gtest.h>

#include <string>

#include "scratch_dir.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/extxyz.hpp"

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
