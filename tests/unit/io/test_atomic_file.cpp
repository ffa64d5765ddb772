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
