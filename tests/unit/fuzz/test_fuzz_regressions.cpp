// Every input that once crashed, hung or tripped a sanitizer in a fuzz target
// (tests/fuzz/regressions/<target>/) is replayed through the target's own code path
// (tests/fuzz/fuzz_inputs.hpp): it must end in a mesopart::Error or succeed, nothing else. Under
// scripts/test --sanitize the sanitizers watch the replay too. The tests beside it check that
// the error each one gets is the clear one.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../../fuzz/fuzz_inputs.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(MESOPART_SOURCE_DIR) / "tests" / "fuzz";

std::vector<unsigned char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The files of tests/fuzz/regressions/<target>/ (none when a target has had no finding).
std::vector<fs::path> regressions(const char* target) {
  std::vector<fs::path> files;
  const fs::path dir = kFuzzDir / "regressions" / target;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST(FuzzRegressions, EveryFindingEndsCleanly) {
  std::size_t replayed = 0;
  for (const fs::path& file : regressions("config")) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    EXPECT_NO_THROW(mesopart::fuzz::config_input(
        std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size())));
    ++replayed;
  }
  for (const fs::path& file : regressions("extxyz")) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    EXPECT_NO_THROW(mesopart::fuzz::extxyz_input(bytes.data(), bytes.size()));
    ++replayed;
  }
  for (const fs::path& file : regressions("checkpoint")) {
    SCOPED_TRACE(file.string());
    const auto bytes = read_bytes(file);
    EXPECT_NO_THROW(
        mesopart::fuzz::checkpoint_input(bytes.data(), bytes.size(), kFuzzDir / "inputs"));
    ++replayed;
  }
  EXPECT_GT(replayed, 0u) << "no inputs under " << (kFuzzDir / "regressions").string();
}
