#include "mesopart/simulation/style_key.hpp"

namespace mesopart {

std::map<std::string, double, std::less<>> read_style_keys(const TomlTable& t,
                                                          const std::vector<StyleKey>& keys) {
  std::map<std::string, double, std::less<>> values;
  for (const StyleKey& k : keys) {
    double value = 0;
    if (k.integer)
      value = k.fallback ? t.optional<int>(k.name, static_cast<int>(*k.fallback), k.range)
                         : t.required<int>(k.name, k.range);
    else
      value = k.fallback ? t.optional<double>(k.name, *k.fallback, k.range)
                         : t.required<double>(k.name, k.range);
    values.emplace(k.name, value);
  }
  return values;
}

}  // namespace mesopart
