// OutputFile's crash consistency: sync() puts what was written on the disk and returns the
// length a checkpoint records; resume_at() cuts the file back to it at the first write (not
// before: a refused resume changes nothing) and refuses a file shorter than recorded.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/output_file.hpp"

using namespace mesopart;

namespace {

using testing_io::ScratchDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(OutputFile, SyncWritesThroughAndReturnsTheLength) {
  ScratchDir dir;
  const std::string path = dir.file("thermo.csv");
  OutputFile out(path, false, "step,x\n");
  // Not even the header before the first write or sync: the run may still fail its set-up.
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(out.sync(), 7u);  // the header alone
  *out << "0,1.5\n";
  // Without a sync the row may sit in the stream's buffer; after it, another reader sees it.
  EXPECT_EQ(out.sync(), 13u);
  EXPECT_EQ(slurp(path), "step,x\n0,1.5\n");
}

TEST(OutputFile, ResumeCutsBackToTheCheckpointLengthAndAppends) {
  ScratchDir dir;
  const std::string path = dir.file("thermo.csv");
  std::uint64_t at_checkpoint = 0;
  {
    OutputFile out(path, false, "step,x\n");
    *out << "0,1\n";
    at_checkpoint = out.sync();
    *out << "1,2\n2,3";  // written after the checkpoint, the last row cut by the crash
    out.flush();
  }
  OutputFile resumed(path, true, "step,x\n");
  resumed.resume_at(at_checkpoint, "state.ckpt");
  EXPECT_EQ(slurp(path), "step,x\n0,1\n1,2\n2,3");  // untouched until the first write
  *resumed << "1,2\n";
  resumed.flush();
  EXPECT_EQ(slurp(path), "step,x\n0,1\n1,2\n");
}

TEST(OutputFile, ResumeRefusesAFileShorterThanRecorded) {
  ScratchDir dir;
  const std::string path = dir.write("traj.xyz", "12345");
  OutputFile resumed(path, true);
  try {
    resumed.resume_at(9, "state_100.ckpt");
    FAIL() << "a file shorter than its checkpoint says was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("state_100.ckpt"), std::string::npos) << what;
    EXPECT_NE(what.find("has 5 bytes but had 9 bytes"), std::string::npos) << what;
  }
  OutputFile missing(dir.file("missing.xyz"), true);
  EXPECT_THROW(missing.resume_at(1, "state.ckpt"), Error);
  // A file that was empty at the checkpoint may be missing: it is created.
  OutputFile empty(dir.file("empty.xyz"), true);
  empty.resume_at(0, "state.ckpt");
  *empty << "x\n";
  empty.flush();
  EXPECT_EQ(slurp(dir.file("empty.xyz")), "x\n");
}

TEST(OutputFile, ADeviceIsNeitherMeasuredNorCut) {
  OutputFile out("/dev/null", false, "header\n");
  *out << "row\n";
  EXPECT_EQ(out.sync(), 0u);
  OutputFile resumed("/dev/null", true);
  resumed.resume_at(100, "state.ckpt");  // no length check, nothing to cut
  *resumed << "row\n";
  resumed.flush();
}
