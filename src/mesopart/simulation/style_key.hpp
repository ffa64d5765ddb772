// StyleKey: one key of a style's input table (an [integrator] style, a contact law, an observer
// table under [output] or [analysis], ...), as the engine's tables of rows declare it: its name,
// type, default, range and meaning. The TOML reader reads a style's keys from its row
// (read_style_keys), refuses the keys of the other rows, and the Python API lists the rows
// (mesopart.styles()).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/io/toml_schema.hpp"

namespace mesopart {

struct StyleKey {
  std::string name;
  bool integer = false;            ///< read as an integer (else a float)
  std::optional<double> fallback;  ///< the default; none: the key is required
  Range range;
  std::string meaning;
  /// Keys that are not numbers (observer tables): "string", "bool", "choice", "3-vector",
  /// "string or list of strings". Empty: a number, `integer` or float.
  std::string type{};
  /// The default where it is not one number: the value of a string, choice or bool key as
  /// written in TOML without quotes ("thermo.csv", "true"), or, for a default the reader
  /// computes, what it is ("half the shortest periodic box length"). Empty with no `fallback`:
  /// required (or, for a string, the empty string).
  std::string default_text{};

  /// "integer", "float", or `type`.
  std::string type_name() const { return !type.empty() ? type : integer ? "integer" : "float"; }
};

/// The values of `keys` in `t` (defaults filled in), each checked against its range.
std::map<std::string, double, std::less<>> read_style_keys(const TomlTable& t,
                                                          const std::vector<StyleKey>& keys);

}  // namespace mesopart
