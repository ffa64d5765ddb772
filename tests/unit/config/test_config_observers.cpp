// The observer tables as rows (simulation/observer_tables): the builder adds the observers in
// the rows' order (which decides the files' and the checkpoints' contents) with the checkpoint
// writer last, the run's analysis schedules come from the analysis rows, and each key is read
// with its row's default and range.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config_outputs.hpp"
#include "mesopart/simulation/observer_tables.hpp"

using namespace mesopart;
using namespace mesopart::config_test;

namespace {

/// Soft spheres on a lattice with every [output] and [analysis] table of plain particles, the
/// tables written in the reverse of the rows' order.
const std::string kEveryTable = R"(
[[species]]
name = "A"
mass = 1.0
radius = 0.5

[particles]
source = "lattice"
lattice = "sc"
count = 27
number_density = 0.5
species = ["A"]
temperature = 1.0

[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 12
cutoff = 1.5

[integrator]
style = "nve"
dt = 0.002

[run]
steps = 10

[analysis.msd]
every = 5

[analysis.rdf]
every = 5
start = 2

[output.lammps_data]
[output.dlpoly_config]
names = "species"
[output.progress]
[output.checkpoint]
every = 5
[output.h5md]
[output.vtk]
[output.trajectory]
[output.thermo]
)";

std::vector<std::string> observer_names(const RunConfig& config) {
  std::vector<std::string> names;
  for (const auto& o : config.simulation->observers()) names.push_back(o->name());
  return names;
}

}  // namespace

TEST(ObserverRows, ObserversAreAddedInTheRowsOrderWithTheCheckpointWriterLast) {
  const RunConfig config = build_input(kEveryTable);
  const std::vector<std::string> names = observer_names(config);
  ASSERT_EQ(names.size(), 9u);
  // The order of the rows, whatever the order of the tables in the file.
  EXPECT_EQ(names, (std::vector<std::string>{"thermo", "extxyz", "vtk", "h5md", "dlpoly_config",
                                             "lammps_data", "rdf", "msd", "checkpoint"}));
  EXPECT_EQ(config.progress_every, 1u);  // max(1, steps/100), the row's stated default
  EXPECT_TRUE(config.checkpoint.enabled);
}

TEST(ObserverRows, AnalysisSchedulesComeFromTheAnalysisRows) {
  // Every analysis table, those with a start key starting at 3; rdf gives no key at all.
  std::string text;
  for (const ObserverRow& row : analysis_rows()) {
    text += "[" + row.path + "]\n";
    if (row.name() == "rdf") continue;
    text += "every = 7\n";
    for (const StyleKey& k : row.keys)
      if (k.name == "start") text += "start = 3\n";
  }
  const TomlDocument doc = TomlDocument::from_string(text, "in.toml");
  const std::vector<AnalysisSchedule> schedules =
      config_detail::analysis_schedules(doc.root().table("analysis"));
  ASSERT_EQ(schedules.size(), analysis_rows().size());
  for (std::size_t k = 0; k < schedules.size(); ++k) {
    const ObserverRow& row = analysis_rows()[k];
    SCOPED_TRACE(row.path);
    EXPECT_EQ(schedules[k].table, row.path);
    const bool default_row = row.name() == "rdf";
    EXPECT_EQ(schedules[k].every, default_row ? *row.key("every").fallback : 7u);
    bool has_start = false;
    for (const StyleKey& key : row.keys) has_start = has_start || key.name == "start";
    EXPECT_EQ(schedules[k].start, has_start && !default_row ? 3u : 0u);
  }
}

TEST(ObserverRows, KeysAreReadWithTheirRowsRanges) {
  // compression's [0, 9] and levcfg's {0, 1, 2} live in the rows only.
  EXPECT_EQ(output_rows()[3].path, "output.h5md");
  const Error compression = caught([] {
    build_input(replace_first(kEveryTable, "[output.h5md]\n", "[output.h5md]\ncompression = 10\n"));
  });
  EXPECT_NE(std::string(compression.what())
                .find("output.h5md.compression = 10 is out of range: "
                      "must be in [0, 9]"),
            std::string::npos)
      << compression.what();
  const Error levcfg = caught([] {
    build_input(
        replace_first(kEveryTable, "names = \"species\"\n", "names = \"species\"\nlevcfg = 3\n"));
  });
  EXPECT_NE(std::string(levcfg.what()).find("levcfg = 3: 0 (positions), 1 (and velocities) or 2"),
            std::string::npos)
      << levcfg.what();
}

TEST(ObserverRows, ARowAsksOnlyForItsOwnKeys) {
  const ObserverRow& thermo = output_rows().front();
  EXPECT_EQ(thermo.path, "output.thermo");
  EXPECT_EQ(thermo.name(), "thermo");
  EXPECT_TRUE(thermo.always);
  EXPECT_EQ(thermo.key("file").default_text, "thermo.csv");
  EXPECT_THROW(thermo.key("levcfg"), std::logic_error);
}
