// Helpers shared by the config tests: a scratch directory per test, catching an Error, and the
// line number of a piece of input text (so expected locations follow the text they test).
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "mesopart/core/error.hpp"
#include "mesopart/simulation/config.hpp"

namespace mesopart::config_test {

/// A fresh, empty directory named after the running test.
inline std::string scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    (std::string("mesopart_config_") + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Runs f, which must throw Error; returns it (a default Error after a test failure).
inline Error caught(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no Error thrown";
  return Error("none");
}

/// 1-based number of the first line of `text` that contains `piece`.
inline int line_of(const std::string& text, const std::string& piece) {
  const auto at = text.find(piece);
  EXPECT_NE(at, std::string::npos) << piece;
  int line = 1;
  for (std::size_t k = 0; k < at; ++k) line += text[k] == '\n';
  return line;
}

/// `text` with the first `from` replaced by `to` (`from` must occur).
inline std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

/// The `where` an error about `key` on the line holding `piece` of in.toml must carry.
inline std::string at_line(const std::string& text, const std::string& piece,
                           const std::string& key) {
  return "in.toml:" + std::to_string(line_of(text, piece)) + ":" + key;
}

/// Builds `text` (named in.toml) with outputs in a scratch directory.
inline RunConfig build_input(const std::string& text, BuildOptions options = {}) {
  if (options.output_directory.empty()) options.output_directory = scratch_dir();
  return build_from_toml_string(text, "in.toml", options);
}

}  // namespace mesopart::config_test
