// The generic validated-TOML layer: typed getters, ranges, choices, suggestions, locations.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "mesopart/core/error.hpp"
#include "config_test_util.hpp"
#include "mesopart/io/toml_schema.hpp"

using namespace mesopart;

namespace {

using config_test::caught;

}  // namespace

TEST(TomlSchema, EditDistanceCountsTranspositionsAsOne) {
  EXPECT_EQ(edit_distance("tau", "tau"), 0);
  EXPECT_EQ(edit_distance("tua", "tau"), 1);
  EXPECT_EQ(edit_distance("gamma", "gama"), 1);
  EXPECT_EQ(edit_distance("skin", "skni"), 1);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(edit_distance("", "abc"), 3);
}

TEST(TomlSchema, NearestWordHonoursTheDistanceLimit) {
  const std::vector<std::string> keys = {"temperature", "tau", "dt", "style"};
  EXPECT_EQ(nearest_word("tua", keys), "tau");
  EXPECT_EQ(nearest_word("temprature", keys), "temperature");
  EXPECT_EQ(nearest_word("stlye", keys), "style");
  // "xyzw" is 4 edits from every key: beyond max(2, 4/3) = 2.
  EXPECT_EQ(nearest_word("xyzw", keys), "");
  // A long word allows len/3 edits: "temperatureee" is 2 away.
  EXPECT_EQ(nearest_word("temperatureee", keys), "temperature");
}

TEST(TomlSchema, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(), "must be > 0");
  EXPECT_EQ(Range::non_negative().describe(), "must be >= 0");
  EXPECT_EQ(Range::open(0, 0.74).describe(), "must be in (0, 0.74)");
  EXPECT_EQ(Range::closed(1, 200).describe(), "must be in [1, 200]");
  EXPECT_EQ(Range::open_closed(0, 0.5).describe(), "must be in (0, 0.5]");
  EXPECT_TRUE(Range::open_closed(0, 0.5).contains(0.5));
  EXPECT_FALSE(Range::open(0, 0.74).contains(0.74));
  EXPECT_TRUE(Range::closed(1, 200).contains(200));
  EXPECT_FALSE(Range::open_closed(0, 0.5).contains(0.0));
  EXPECT_FALSE(Range::positive().contains(0.0));
  EXPECT_TRUE(Range::any().contains(-1e300));
}

TEST(TomlSchema, TypedGettersAcceptIntegersForFloats) {
  const auto doc = TomlDocument::from_string(R"(
[a]
x = 3
y = 2.5
n = 7
flag = true
name = "lj"
v = [1, 2.5, 3]
p = [true, false, true]
names = ["A", "B"]
one = "A"
)",
                                             "t.toml");
  const TomlTable a = doc.root().table("a");
  EXPECT_DOUBLE_EQ(a.required<double>("x"), 3.0);
  EXPECT_DOUBLE_EQ(a.required<double>("y"), 2.5);
  EXPECT_EQ(a.required<int>("n"), 7);
  EXPECT_EQ(a.required<std::uint64_t>("n"), 7u);
  EXPECT_TRUE(a.required<bool>("flag"));
  EXPECT_EQ(a.required<std::string>("name"), "lj");
  const Vec3 v = a.required<Vec3>("v");
  EXPECT_DOUBLE_EQ(v.y, 2.5);
  const auto p = a.required<std::array<bool, 3>>("p");
  EXPECT_FALSE(p[1]);
  EXPECT_EQ(a.required<std::vector<std::string>>("names").size(), 2u);
  EXPECT_EQ(a.required<std::vector<std::string>>("one"), std::vector<std::string>{"A"});
  EXPECT_DOUBLE_EQ(a.optional<double>("absent", 4.5), 4.5);
  EXPECT_FALSE(a.find<double>("absent").has_value());
  EXPECT_NO_THROW(doc.finish());
}

TEST(TomlSchema, UnreadKeysAreReportedInFileOrder) {
  const auto doc = TomlDocument::from_string("[a]\nx = 1\nzz = 2\ny = 3\n", "t.toml");
  const TomlTable a = doc.root().table("a");
  a.required<double>("x");
  a.has("y");  // known but not read: still unknown to finish()
  const Error e = caught([&] { doc.finish(); });
  EXPECT_EQ(e.where(), "t.toml:3:a.zz");
  EXPECT_EQ(e.message(), "unknown key 'a.zz'");
  EXPECT_NE(e.hint().find("'x', 'y'"), std::string::npos) << e.hint();
}

TEST(TomlSchema, ArrayOfTablesPathsCarryTheIndex) {
  const auto doc = TomlDocument::from_string(R"(
[[pair]]
style = "lj"

[[pair]]
style = "lj"
epsilon = -1
)",
                                             "t.toml");
  const auto pairs = doc.root().tables("pair");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].path(), "pair[1]");
  const Error e = caught([&] { pairs[1].required<double>("epsilon", Range::positive()); });
  EXPECT_EQ(e.where(), "t.toml:7:pair[1].epsilon");
  EXPECT_EQ(e.message(), "pair[1].epsilon = -1 is out of range: must be > 0");
}

TEST(TomlSchema, IntegerOutOfIntRangeIsRefused) {
  const auto doc = TomlDocument::from_string("n = 10000000000\nm = -3\n", "t.toml");
  const Error e = caught([&] { doc.root().required<int>("n"); });
  EXPECT_EQ(e.where(), "t.toml:1:n");
  EXPECT_NE(e.message().find("out of range"), std::string::npos) << e.message();
  const Error u = caught([&] { doc.root().required<std::uint64_t>("m"); });
  EXPECT_EQ(u.message(), "m = -3 is out of range: must be >= 0");
}

TEST(TomlSchema, VectorNeedsThreeNumbers) {
  const auto doc =
      TomlDocument::from_string("a = [1, 2]\nb = [1, \"x\", 3]\nc = [1, -2, 3]\n", "t.toml");
  const TomlTable r = doc.root();
  EXPECT_NE(caught([&] { r.required<Vec3>("a"); }).message().find("expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_EQ(caught([&] { r.required<Vec3>("b"); }).where(), "t.toml:2:b");
  const Error c = caught([&] { r.required<Vec3>("c", Range::positive()); });
  EXPECT_EQ(c.message(), "c[1] = -2 is out of range: must be > 0");
}

TEST(TomlSchema, NonFiniteNumbersAreRefused) {
  const auto doc = TomlDocument::from_string("x = nan\ny = inf\n", "t.toml");
  EXPECT_NE(caught([&] { doc.root().required<double>("x"); }).message().find("finite"),
            std::string::npos);
  EXPECT_NE(caught([&] { doc.root().required<double>("y"); }).message().find("finite"),
            std::string::npos);
}

TEST(TomlSchema, ChoiceSuggestsTheNearestOption) {
  const auto doc = TomlDocument::from_string("style = \"berendson\"\n", "t.toml");
  const Error e = caught([&] { doc.root().required_choice("style", {"nve", "berendsen"}); });
  EXPECT_EQ(e.where(), "t.toml:1:style");
  EXPECT_EQ(e.message(),
            "style = \"berendson\" is not a valid choice: must be one of \"nve\", \"berendsen\"");
  EXPECT_EQ(e.hint(), "did you mean \"berendsen\"?");
}

TEST(TomlSchema, ForbiddenKeyGivesTheReason) {
  const auto doc = TomlDocument::from_string("[i]\nstyle = \"nve\"\ntau = 1\n", "t.toml");
  const Error e =
      caught([&] { doc.root().table("i").forbid("tau", "it is used only with berendsen"); });
  EXPECT_EQ(e.where(), "t.toml:3:i.tau");
  EXPECT_EQ(e.message(), "'i.tau' is not allowed here: it is used only with berendsen");
}

TEST(TomlSchema, SubTableOfWrongTypeIsAnError) {
  const auto doc = TomlDocument::from_string("box = 3\nspecies = 1\n", "t.toml");
  const Error e = caught([&] { doc.root().table("box"); });
  EXPECT_EQ(e.where(), "t.toml:1:box");
  EXPECT_NE(e.message().find("expected a table"), std::string::npos);
  const Error s = caught([&] { doc.root().tables("species"); });
  EXPECT_NE(s.message().find("expected an array of tables ([[species]])"), std::string::npos)
      << s.message();
}
