#include <gtest/gtest.h>

#include <string>

#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_fingerprint.hpp"
#include "mesopart/io/toml_schema.hpp"

using namespace mesopart;

namespace {

InputFingerprint from_toml(const std::string& text) {
  const TomlDocument doc = TomlDocument::from_string(text, "in.toml");
  InputFingerprint fp;
  add_toml_values(fp, doc, {"run.steps", "output"});
  return fp;
}

const FingerprintEntry* find(const InputFingerprint& fp, const std::string& key) {
  for (const FingerprintEntry& e : fp.entries)
    if (e.key == key) return &e;
  return nullptr;
}

}  // namespace

TEST(CheckpointFingerprint, TomlValuesAreKeyedByTheirPathAndRunControlIsMarked) {
  const InputFingerprint fp = from_toml(R"(
[run]
steps = 100
threads = 2
[[pair]]
style = "lj"
[[pair]]
style = "dpd"
a = 25
gamma = 4.5
[box]
lengths = [1, 2.5, 3e-3]
periodic = [true, false, true]
[output.thermo]
every = 10
[outputs_are_not_output]
x = "q"
)");
  ASSERT_NE(find(fp, "pair[1].a"), nullptr);
  EXPECT_EQ(find(fp, "pair[1].a")->value, "25");
  EXPECT_EQ(find(fp, "pair[1].gamma")->value, "4.5");
  EXPECT_EQ(find(fp, "pair[0].style")->value, "\"lj\"");
  EXPECT_EQ(find(fp, "box.lengths")->value, "[1, 2.5, 0.003]");
  EXPECT_EQ(find(fp, "box.periodic")->value, "[true, false, true]");
  EXPECT_TRUE(find(fp, "run.steps")->run_control);
  EXPECT_FALSE(find(fp, "run.threads")->run_control);  // not in this test's run-control list
  EXPECT_TRUE(find(fp, "output.thermo.every")->run_control);
  EXPECT_FALSE(find(fp, "outputs_are_not_output.x")->run_control);
  EXPECT_FALSE(find(fp, "pair[1].a")->run_control);
}

TEST(CheckpointFingerprint, AnIntegerAndTheSameFloatAgree) {
  const auto c = compare_fingerprints(from_toml("[a]\nx = 2\n"), from_toml("[a]\nx = 2.0\n"));
  EXPECT_TRUE(c.refused.empty());
  EXPECT_TRUE(c.taken_from_input.empty());
}

TEST(CheckpointFingerprint, ComparisonSeparatesStructureFromRunControl) {
  const InputFingerprint checkpoint = from_toml(R"(
[run]
steps = 100
[a]
x = 1
gone = "y"
[output.thermo]
every = 10
[output.rdf]
every = 5
)");
  const InputFingerprint input = from_toml(R"(
[run]
steps = 200
[a]
x = 1.5
new = true
[output.thermo]
every = 10
[output.trajectory]
every = 7
)");
  const FingerprintComparison c = compare_fingerprints(checkpoint, input);
  const std::vector<std::string> refused = {
      "a.gone: \"y\" in the checkpoint, not given in the input",
      "a.x: 1 in the checkpoint, 1.5 in the input",
      "a.new: not given in the checkpoint's input, true in the input"};
  EXPECT_EQ(c.refused, refused);
  const std::vector<std::string> taken = {
      "output.rdf.every not in the input (checkpoint had 5)",
      "run.steps = 200 from the input (checkpoint had 100)",
      "output.trajectory.every = 7 from the input (checkpoint had none)"};
  EXPECT_EQ(c.taken_from_input, taken);
}

TEST(CheckpointFingerprint, CheckThrowsListingTheFirstDifferencesAndCountingTheRest) {
  InputFingerprint a, b;
  for (int k = 0; k < 11; ++k) {
    a.add("k" + std::to_string(k), "1");
    b.add("k" + std::to_string(k), "2");
  }
  a.add("dt", "0.04", true);
  b.add("dt", "0.01", true);
  try {
    check_fingerprint(a, b, "state.ckpt");
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "state.ckpt");
    EXPECT_NE(e.message().find("another input: 11 structural differences:\n    k0: 1 in the "
                               "checkpoint, 2 in the input\n"),
              std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("k7: 1 in the checkpoint"), std::string::npos);
    EXPECT_EQ(e.message().find("k8:"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("... and 3 more"), std::string::npos) << e.message();
  }
  // Equal structure: the run-control note comes back.
  b.entries.clear();
  for (int k = 0; k < 11; ++k) b.add("k" + std::to_string(k), "1");
  b.add("dt", "0.01", true);
  EXPECT_EQ(check_fingerprint(a, b, "state.ckpt"),
            std::vector<std::string>{"dt = 0.01 from the input (checkpoint had 0.04)"});
}

TEST(CheckpointFingerprint, SaveLoadRoundTrip) {
  InputFingerprint fp = from_toml("[run]\nsteps = 5\n[x]\ny = \"z\"\n");
  fp.add("particles", "4000");
  ByteWriter w;
  fp.save(w);
  ByteReader r(w.bytes());
  const InputFingerprint back = InputFingerprint::load(r);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(back.entries, fp.entries);
}

TEST(CheckpointFingerprint, SystemStructureNamesSpeciesAndTheirMotion) {
  System s;
  s.box = Box({0, 0, 0}, {4, 4, 4}, {true, true, false});
  Species grain{"grain", 1.0, 0.5};
  Species lid{"lid", 2.0, 0.25};
  lid.frozen = true;
  lid.move_velocity = {0, 0, -0.5};
  lid.move_start = 0.25;
  s.species.add(grain);
  s.species.add(lid);
  s.particles.add({1, 1, 1}, {}, 1.0, 0.5, 0, 0);
  s.particles.add({2, 2, 2}, {}, 2.0, 0.25, 1, 1);
  s.particles.add({3, 3, 3}, {}, 2.0, 0.25, 1, 2);
  InputFingerprint fp;
  add_system_structure(fp, s);
  EXPECT_EQ(find(fp, "particles")->value, "3");
  EXPECT_EQ(find(fp, "species")->value, "['grain', 'lid']");
  EXPECT_EQ(find(fp, "species 'lid' particles")->value, "2");
  EXPECT_EQ(find(fp, "species 'lid' mass")->value, "2");
  EXPECT_EQ(find(fp, "species 'lid' frozen")->value, "true");
  EXPECT_EQ(find(fp, "species 'lid' move_velocity")->value, "[0, 0, -0.5]");
  EXPECT_EQ(find(fp, "species 'lid' move_start")->value, "0.25");
  EXPECT_EQ(find(fp, "species 'grain' move_velocity"), nullptr);
  EXPECT_EQ(find(fp, "box periodic")->value, "[true, true, false]");

  // The defect of issue 13: a lost frozen flag or motion is a structural difference.
  System other = s;
  other.species[1].move_velocity = {0, 0, 0};
  InputFingerprint fq;
  add_system_structure(fq, other);
  EXPECT_EQ(compare_fingerprints(fp, fq).refused,
            std::vector<std::string>{"species 'lid' move_velocity: [0, 0, -0.5] in the checkpoint, "
                                     "[0, 0, 0] in the input"});
}
