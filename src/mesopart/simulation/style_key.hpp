// StyleKey: one key of a style's input table (an [integrator] style, a contact law, ...), as the
// engine's tables of styles declare it: its name, type, default, range and meaning. The TOML
// reader reads a style's keys from its row (read_style_keys), refuses the keys of the other
// rows, and the Python API lists the rows (mesopart.styles()).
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
};

/// The values of `keys` in `t` (defaults filled in), each checked against its range.
std::map<std::string, double, std::less<>> read_style_keys(const TomlTable& t,
                                                          const std::vector<StyleKey>& keys);

}  // namespace mesopart
