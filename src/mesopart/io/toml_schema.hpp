// Validated access to a TOML input: a TomlDocument owns the parsed file; a TomlTable views one
// table, knows its file and dotted key path, reads typed values with ranges and choices, and
// remembers what was read so finish() can refuse unknown keys with a "did you mean". Errors
// are mesopart::Error with where() = "file:line:dotted.key". Knows nothing of mesopart inputs.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "mesopart/core/vec3.hpp"

namespace mesopart {

/// An allowed interval of numbers, e.g. Range::positive() for "> 0". Unbounded by default.
struct Range {
  std::optional<double> min, max;
  bool min_inclusive = true, max_inclusive = true;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::nullopt, false, true}; }
  static Range non_negative() { return {0.0, std::nullopt, true, true}; }
  static Range at_least(double lo) { return {lo, std::nullopt, true, true}; }
  static Range greater_than(double lo) { return {lo, std::nullopt, false, true}; }
  static Range at_most(double hi) { return {std::nullopt, hi, true, true}; }
  /// [lo, hi]
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi)
  static Range open(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static Range open_closed(double lo, double hi) { return {lo, hi, false, true}; }

  bool contains(double value) const;
  /// "must be > 0", "must be in (0, 0.74)", ...; empty when unbounded.
  std::string describe() const;
};

/// Optimal-string-alignment Damerau-Levenshtein distance: insertions, deletions,
/// substitutions and transpositions of neighbouring characters each cost 1.
int edit_distance(std::string_view a, std::string_view b);
/// The candidate nearest to `word` if its distance is <= max(2, |word| / 3) and shorter than
/// the longer of the two words (so "zz" never suggests "x"), else empty. Ties: the first.
std::string nearest_word(std::string_view word, const std::vector<std::string>& candidates);

class TomlTable;

/// The parsed input plus the bookkeeping of which keys were read.
class TomlDocument {
 public:
  /// Reads and parses `path`; "cannot open input file" or a syntax error as Error.
  static TomlDocument from_file(const std::string& path);
  /// Parses `text`; `name` stands for the file name in every where().
  static TomlDocument from_string(std::string_view text, std::string name);

  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;
  ~TomlDocument();

  /// The file name as given (used in every where()).
  const std::string& name() const;
  /// The parsed tree itself, for readers that walk every value (the checkpoint fingerprint);
  /// reading through it marks nothing as read.
  const toml::table& tree() const;
  TomlTable root() const;
  /// Throws for the first key (in file order) anywhere in the document that was never read.
  void finish() const;

  struct State;

 private:
  explicit TomlDocument(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// A view of one table (or of a table that is absent from the file: then every key is
/// missing). Cheap to copy; valid while its TomlDocument lives.
class TomlTable {
 public:
  /// Dotted path of this table ("" for the root, "pair[0].coeff[1]" inside arrays).
  const std::string& path() const { return path_; }
  /// The dotted path of `key` in this table.
  std::string key_path(std::string_view key) const;
  /// Whether the table itself is in the file.
  bool present() const { return table_ != nullptr; }
  /// Whether `key` is given. Makes `key` a known key (for suggestions) but does not read it.
  bool has(std::string_view key) const;

  /// Reads a required value. T is one of double, std::int64_t, int, std::uint64_t, bool,
  /// std::string, Vec3, std::array<bool, 3>, std::vector<double>, std::vector<std::string>.
  /// Numbers (and each element of a numeric array) must lie in `range`; integers are
  /// accepted where a float is expected but not the other way round. A single string is
  /// accepted as a std::vector<std::string> of one.
  template <class T>
  T required(std::string_view key, const Range& range = Range::any()) const;
  /// Reads a value, or returns `fallback` (unchecked) when the key is absent.
  template <class T>
  T optional(std::string_view key, const T& fallback, const Range& range = Range::any()) const;
  /// Reads a value when present.
  template <class T>
  std::optional<T> find(std::string_view key, const Range& range = Range::any()) const;

  /// A string that must be one of `choices`.
  std::string required_choice(std::string_view key, const std::vector<std::string>& choices) const;
  std::string optional_choice(std::string_view key, std::string_view fallback,
                              const std::vector<std::string>& choices) const;

  /// Sub-table `key`; an absent one gives an empty view (present() false).
  TomlTable table(std::string_view key) const;
  /// Sub-table that must be present.
  TomlTable required_table(std::string_view key) const;
  /// Array of tables [[key]]; absent gives an empty vector.
  std::vector<TomlTable> tables(std::string_view key) const;

  /// Refuses `key` if it is given, saying `reason` (e.g. "it is used only with style =
  /// \"berendsen\""). The key is not made known, so it is never suggested.
  void forbid(std::string_view key, std::string_view reason) const;

  /// "file:line:path.key" for `key` (its own line when present, else the table's).
  std::string where(std::string_view key) const;
  /// "file:line:path" for this table.
  std::string where() const;
  /// Throws an Error located at `key` (for checks that need more than one key).
  [[noreturn]] void fail(std::string_view key, const std::string& message,
                         const std::string& hint = {}) const;

  /// Throws for the first key in this table (or below it) that was never read.
  void finish() const;

 private:
  friend class TomlDocument;
  TomlTable(TomlDocument::State* doc, const toml::table* table, std::string path)
      : doc_(doc), table_(table), path_(std::move(path)) {}
  /// Looks `key` up, marks it read and known; nullptr when absent.
  const toml::node* lookup(std::string_view key) const;
  [[noreturn]] void missing(std::string_view key) const;

  TomlDocument::State* doc_;
  const toml::table* table_;
  std::string path_;
};

}  // namespace mesopart
