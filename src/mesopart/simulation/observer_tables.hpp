// The observers as rows: every table under [output] and [analysis] (the writers and the
// on-the-fly analyses of a step-based run), each with its path, a summary, its keys (type,
// default, range, meaning) and the function that reads the table and adds its observer. The
// TOML reader (config_outputs: read_output, read_analysis, analysis_schedules) loops over these
// rows, the Python API lists them (mesopart.styles()), and a docs test checks that
// docs/input-reference.md names every table and key. A new observer = its reader (beside the
// others of its family) + one row in observer_tables.cpp.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config.hpp"
#include "mesopart/simulation/style_key.hpp"

namespace mesopart {

class Simulation;
struct GranularParts;

/// What a row's reader needs, and what [output] decides besides observers.
struct ObserverContext {
  Simulation& sim;
  std::filesystem::path directory;          ///< relative file names are taken here
  bool append = false;                      ///< a resumed run: time series are continued
  bool rotating = false;                    ///< the particles turn: frames carry omega
  std::uint64_t steps = 0;                  ///< [run] steps ([output.progress]'s default)
  const GranularParts* granular = nullptr;  ///< the DEM parts (never null while reading)
  /// Set by [output.checkpoint]: the writer itself is added last, by the builder, so that a
  /// checkpoint holds every other observer's sample of its step.
  CheckpointPlan checkpoint{};
  std::uint64_t progress_every = 1;  ///< set by [output.progress]
};

/// Which part of the engine an observer looks at (the granular and body tables are refused
/// without a [granular] law, walls, frozen species or rigid bodies).
enum class ObserverFamily { particles, granular, bodies };

struct ObserverRow {
  std::string path;     ///< "output.thermo", "analysis.rdf": the table's dotted path
  std::string summary;  ///< one line
  ObserverFamily family = ObserverFamily::particles;
  /// Read even when the table is absent, so its defaults apply ([output.thermo] writes
  /// thermo.csv, [output.progress] prints progress lines).
  bool always = false;
  std::vector<StyleKey> keys;
  /// Reads the table `t` (present, or absent for an `always` row) and adds its observer.
  void (*read)(const TomlTable& t, const ObserverRow& row, ObserverContext& c) = nullptr;

  /// The table's name in [output] or [analysis]: "thermo", "rdf".
  std::string_view name() const;
  /// The row's key `name`; a reader asking for a key its row lacks is a bug (std::logic_error).
  const StyleKey& key(std::string_view name) const;
};

/// The [output.*] rows, in the order they are read and their observers added: that order
/// decides the order of the files' contents and of the checkpoints' observer sections.
const std::vector<ObserverRow>& output_rows();
/// The [analysis.*] rows, in the same sense.
const std::vector<ObserverRow>& analysis_rows();

/// Reads the rows of `rows` (all, or those of `family` only) from `parent` ([output] or
/// [analysis]), in their order.
void read_observer_rows(const std::vector<ObserverRow>& rows, const TomlTable& parent,
                        ObserverContext& c, std::optional<ObserverFamily> family = std::nullopt);

/// Key `k` of `t` with the row's default and range: a number from `fallback`, a string or
/// choice from `default_text`, a bool from `default_text` "true" or "false".
template <class T>
T read_key(const TomlTable& t, const StyleKey& k);
/// Key `k` of `t` with the row's range and a default the reader computes.
template <class T>
T read_key(const TomlTable& t, const StyleKey& k, const T& fallback) {
  return t.optional<T>(k.name, fallback, k.range);
}
/// Choice key `k` of `t`, one of `choices`, with the row's default.
std::string read_choice(const TomlTable& t, const StyleKey& k,
                        const std::vector<std::string>& choices);
/// Key `k` of `t`, when given, checked against the row's range.
template <class T>
std::optional<T> find_key(const TomlTable& t, const StyleKey& k) {
  return t.find<T>(k.name, k.range);
}

/// `range` with its upper end at `hi` (included): a row's range capped by a bound only the
/// system knows (half the box, for an r_max).
inline Range capped_at(Range range, double hi) {
  range.max = hi;
  range.max_inclusive = true;
  return range;
}

}  // namespace mesopart
