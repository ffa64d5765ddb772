// The inputs printed in docs/input-reference.md and the files in examples/ must build (and the
// documented ones set up): a key renamed in the code without the docs fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "mesopart/simulation/config_event_driven.hpp"
#include "mesopart/simulation/contact_laws.hpp"
#include "mesopart/simulation/integrator_styles.hpp"
#include "mesopart/simulation/observer_tables.hpp"
#include "mesopart/simulation/pair_keys.hpp"

using namespace mesopart;
using namespace mesopart::config_test;
namespace fs = std::filesystem;

namespace {

/// The ```toml blocks of a Markdown file that are whole inputs (they have a [run] table).
std::vector<std::string> complete_toml_blocks(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> blocks;
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```toml") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      if (block.find("\n[run]\n") != std::string::npos) blocks.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return blocks;
}

}  // namespace

TEST(ConfigDocs, ReferenceExamplesBuildAndSetUp) {
  const auto blocks =
      complete_toml_blocks(std::string(MESOPART_SOURCE_DIR) + "/docs/input-reference.md");
  ASSERT_GE(blocks.size(), 2u);  // the minimal and the complete example
  for (const std::string& text : blocks) {
    SCOPED_TRACE(text.substr(0, 200));
    if (text.find("[event_driven]") != std::string::npos) {
      EXPECT_NO_THROW(
          build_event_driven_from_toml_string(text, "in.toml", BuildOptions{false, scratch_dir()}));
      continue;
    }
    RunConfig config = build_input(text);
    const MinimizeReport report = minimize_before_run(config);
    if (config.minimize.enabled) {
      EXPECT_GT(report.fire.steps, 0u);
      EXPECT_TRUE(report.fire.converged) << report.summary;
    }
    EXPECT_NO_THROW(config.simulation->setup());
  }
}

TEST(ConfigDocs, ExampleFilesBuild) {
  const fs::path dir = fs::path(MESOPART_SOURCE_DIR) / "examples";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no examples/";
  int built = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    BuildOptions options;
    options.output_directory = scratch_dir();
    if (is_event_driven_input(entry.path().string()))
      EXPECT_NO_THROW(build_event_driven_from_toml_file(entry.path().string(), options));
    else
      EXPECT_NO_THROW(build_from_toml_file(entry.path().string(), options));
    ++built;
  }
  EXPECT_GT(built, 0);
}

/// The text of the section of docs/input-reference.md headed `heading` (up to the next "## ").
static std::string reference_section(const std::string& heading) {
  std::ifstream in(std::string(MESOPART_SOURCE_DIR) + "/docs/input-reference.md");
  std::stringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  const auto start = text.find("\n" + heading + "\n");
  if (start == std::string::npos) return {};
  const auto end = text.find("\n## ", start + heading.size() + 2);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

TEST(ConfigDocs, EveryIntegratorStyleAndKeyIsInTheReference) {
  const std::string section = reference_section("## `[integrator]`");
  ASSERT_FALSE(section.empty());
  for (const IntegratorStyle& style : integrator_styles()) {
    EXPECT_NE(section.find("`\"" + style.name + "\"`"), std::string::npos) << style.name;
    for (const IntegratorKey& key : style.keys)
      EXPECT_NE(section.find("| `" + key.name + "`"), std::string::npos)
          << style.name << ": " << key.name;
  }
}

/// The line of the first Markdown table row in `text` from `from` on that starts "| `key`".
static std::string table_row(const std::string& text, const std::string& key,
                             std::size_t from = 0) {
  const auto at = text.find("\n| `" + key + "`", from);
  if (at == std::string::npos) return {};
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

TEST(ConfigDocs, EveryPairStyleAndKeyIsInTheReferenceWithItsRange) {
  const std::string section = reference_section("## `[[pair]]`");
  ASSERT_FALSE(section.empty());
  for (const PairStyle& style : pair_styles())
    EXPECT_NE(section.find("`\"" + std::string(style.name) + "\"`"), std::string::npos)
        << style.name;
  const auto coeff = section.find("### Explicit pairs: `[[pair.coeff]]`");
  ASSERT_NE(coeff, std::string::npos);
  for (const PairKeyRow& row : pair_keys()) {
    // The [[pair]] table gives each key with the range the reader enforces ("must be > 0" is
    // written `> 0`, "must be in [1, 200]" `[1, 200]`).
    const std::string line = table_row(section, row.key.name);
    ASSERT_FALSE(line.empty()) << row.key.name;
    std::string range = row.key.range.describe();
    for (const std::string prefix : {"must be in ", "must be "})
      if (range.rfind(prefix, 0) == 0) {
        range = range.substr(prefix.size());
        break;
      }
    if (!range.empty()) {
      EXPECT_NE(line.find("`" + range + "`"), std::string::npos) << line;
    }
    // A per-pair key is in the [[pair.coeff]] table too; a whole-table key is not.
    EXPECT_EQ(!table_row(section, row.key.name, coeff).empty(), row.field != nullptr)
        << row.key.name;
  }
}

TEST(ConfigDocs, EveryContactLawAndKeyIsInTheReference) {
  const std::string section = reference_section("### `[granular]`");
  ASSERT_FALSE(section.empty());
  for (const NormalLawRow& law : normal_laws()) {
    EXPECT_NE(section.find("\"" + law.name + "\""), std::string::npos) << law.name;
    for (const StyleKey& key : law.keys)
      EXPECT_NE(section.find("`" + key.name + "`"), std::string::npos) << law.name << ": " << key.name;
  }
  for (const TangentialLawRow& law : tangential_laws()) {
    EXPECT_NE(section.find("\"" + law.name + "\""), std::string::npos) << law.name;
    for (const StyleKey& key : law.keys)
      EXPECT_NE(section.find("`" + key.name + "`"), std::string::npos) << law.name << ": " << key.name;
  }
}

/// The section of docs/input-reference.md whose heading (of any level) is `title`: from the
/// heading to the next heading of the same or a higher level.
static std::string reference_subsection(const std::string& title) {
  std::ifstream in(std::string(MESOPART_SOURCE_DIR) + "/docs/input-reference.md");
  std::string line, section;
  std::size_t level = 0;
  bool inside = false, in_code = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) in_code = !in_code;
    const std::size_t hashes = in_code ? 0 : line.find_first_not_of('#');
    const bool heading = hashes > 0 && hashes != std::string::npos && line[hashes] == ' ';
    if (inside && heading && hashes <= level) break;
    if (!inside && heading && line.substr(hashes + 1) == title) {
      inside = true;
      level = hashes;
    }
    if (inside) section += line + "\n";
  }
  return section;
}

/// Whether a row of a key table in `section` names `key` in its first cell.
static bool key_row(const std::string& section, const std::string& key) {
  std::istringstream lines(section);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    const std::string first = line.substr(0, line.find('|', 1));
    if (first.find("`" + key + "`") != std::string::npos) return true;
  }
  return false;
}

TEST(ConfigDocs, EveryObserverTableAndKeyIsInTheReference) {
  std::size_t rows = 0;
  for (const auto* table : {&output_rows(), &analysis_rows()})
    for (const ObserverRow& row : *table) {
      ++rows;
      const std::string section = reference_subsection("`[" + row.path + "]`");
      ASSERT_FALSE(section.empty()) << "no heading `[" << row.path << "]`";
      EXPECT_FALSE(row.summary.empty()) << row.path;
      for (const StyleKey& key : row.keys) {
        EXPECT_TRUE(key_row(section, key.name)) << row.path << ": " << key.name;
        EXPECT_FALSE(key.meaning.empty()) << row.path << ": " << key.name;
      }
    }
  EXPECT_GE(rows, 18u);
}
