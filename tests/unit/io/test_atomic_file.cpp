#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/atomic_file.hpp"

using namespace mesopart;
namespace fs = std::filesystem;

namespace {

using testing_io::ScratchDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(AtomicFile, CreatesFileWithExactBytes) {
  ScratchDir dir;
  const std::string path = dir.file("a.bin");
  const std::string bytes("one\0two\nthree", 13);
  write_file_atomically(path, bytes);
  EXPECT_EQ(slurp(path), bytes);
  EXPECT_EQ(dir.entry_count(), 1u);
}

TEST(AtomicFile, ReplacesOldContentAndLeavesNoTempFile) {
  ScratchDir dir;
  const std::string path = dir.file("state.ckpt");
  write_file_atomically(path, std::string(10000, 'x'));
  write_file_atomically(path, "short");
  EXPECT_EQ(slurp(path), "short");  // no tail of the longer old content
  EXPECT_EQ(dir.entry_count(), 1u);
  EXPECT_FALSE(fs::exists(path + ".tmp." + std::to_string(::getpid())));
}

TEST(AtomicFile, StaleTempFileFromCrashedRunIsOverwritten) {
  ScratchDir dir;
  const std::string path = dir.file("state.ckpt");
  // A crashed earlier process with the same pid left a longer temp file behind.
  std::ofstream(path + ".tmp." + std::to_string(::getpid())) << std::string(5000, 'z');
  write_file_atomically(path, "fresh");
  EXPECT_EQ(slurp(path), "fresh");
  EXPECT_EQ(dir.entry_count(), 1u);
}

TEST(AtomicFile, MissingDirectoryThrowsNamingPathAndReason) {
  ScratchDir dir;
  const std::string path = dir.file("no_such_dir/out.bin");
  try {
    write_file_atomically(path, "data");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(AtomicFile, FailedRenameRemovesTempFileAndKeepsTarget) {
  ScratchDir dir;
  // A non-empty directory at the target path: the temp file is written, then rename fails.
  const std::string path = dir.file("target");
  fs::create_directories(fs::path(path) / "keep");
  try {
    write_file_atomically(path, "data");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(e.message().find("cannot rename"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(fs::path(path) / "keep"));
  EXPECT_EQ(dir.entry_count(), 1u);  // only the directory: the temp file is gone
}

// A temp file that a process killed while writing left behind: removed when its process is gone
// (or had this process's pid, necessarily an earlier process), kept while it lives.
TEST(AtomicFile, StaleTempFilesOfGoneProcessesAreRemoved) {
  ScratchDir dir;
  const long dead = 999999999;  // above any pid_max: no such process
  const long alive = static_cast<long>(::getppid());
  const long self = static_cast<long>(::getpid());
  for (const std::string name :
       {"state_100.ckpt.tmp.999999999", "state_7.ckpt.tmp.999999999", "rdf.csv.tmp.999999999"})
    dir.write(name, "partial");
  dir.write("state_100.ckpt.tmp." + std::to_string(alive), "being written");
  dir.write("state_20.ckpt.tmp." + std::to_string(self), "from an earlier process");
  // Not temp files of the targets: another name, no number, a non-numeric pid, a stray suffix.
  for (const std::string name : {"other.ckpt.tmp.999999999", "state_.ckpt.tmp.999999999",
                                 "state_x.ckpt.tmp.999999999", "state_1.ckpt.tmp.12a",
                                 "state_1.ckpt.old.tmp.999999999"})
    dir.write(name, "keep");
  const auto removed = remove_stale_temp_files(dir.file("state_{step}.ckpt"));
  ASSERT_EQ(removed.size(), 3u);
  EXPECT_EQ(removed[0].path, dir.file("state_100.ckpt.tmp.999999999"));
  EXPECT_EQ(removed[0].pid, dead);
  EXPECT_EQ(removed[1].path, dir.file("state_20.ckpt.tmp." + std::to_string(self)));
  EXPECT_EQ(removed[2].path, dir.file("state_7.ckpt.tmp.999999999"));
  EXPECT_TRUE(fs::exists(dir.file("state_100.ckpt.tmp." + std::to_string(alive))));
  EXPECT_TRUE(fs::exists(dir.file("rdf.csv.tmp.999999999")));  // another target
  const auto rdf = remove_stale_temp_files(dir.file("rdf.csv"));
  ASSERT_EQ(rdf.size(), 1u);
  EXPECT_FALSE(fs::exists(dir.file("rdf.csv.tmp.999999999")));
  EXPECT_EQ(dir.entry_count(), 6u);  // the live one and the five that are not temp files
  EXPECT_TRUE(remove_stale_temp_files(dir.file("missing_dir/state.ckpt")).empty());
}

TEST(AtomicFile, TempPathIsTheOneWriteUses) {
  EXPECT_EQ(temp_path_for("out/state.ckpt", 42), "out/state.ckpt.tmp.42");
}
