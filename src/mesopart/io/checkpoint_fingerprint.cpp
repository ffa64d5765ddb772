#include "mesopart/io/checkpoint_fingerprint.hpp"

#include <fmt/format.h>

#include <map>
#include <sstream>

#include "mesopart/core/error.hpp"
#include "mesopart/io/toml_schema.hpp"

namespace mesopart {

namespace {

/// The most differences one refusal lists; the rest are counted.
constexpr std::size_t kMaxListedDifferences = 8;

std::string text(double x) {
  return fmt::format("{}", x);
}
std::string text(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", v.x, v.y, v.z);
}
std::string text(bool b) {
  return b ? "true" : "false";
}

std::string node_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return fmt::format("\"{}\"", s->get());
  if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
  // A float prints in shortest round-trip form, so 2 and 2.0 (the same input) agree.
  if (const auto* f = node.as_floating_point()) return text(f->get());
  if (const auto* b = node.as_boolean()) return text(b->get());
  if (const auto* a = node.as_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < a->size(); ++k)
      s += (k ? ", " : "") + node_text(*a->get(k));
    return s + "]";
  }
  std::ostringstream out;  // dates, times and inline tables inside arrays
  node.visit([&](const auto& n) { out << n; });
  return out.str();
}

bool is_run_control(const std::string& key, const std::vector<std::string_view>& run_control) {
  for (std::string_view prefix : run_control) {
    if (key.size() < prefix.size() || key.compare(0, prefix.size(), prefix) != 0) continue;
    if (key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[')
      return true;
  }
  return false;
}

void walk(InputFingerprint& fp, const toml::table& table, const std::string& path,
          const std::vector<std::string_view>& run_control) {
  for (const auto& [name, node] : table) {
    const std::string key = path.empty() ? std::string(name.str())
                                         : path + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      walk(fp, *sub, key, run_control);
    } else if (node.is_array_of_tables()) {
      const toml::array& array = *node.as_array();
      for (std::size_t k = 0; k < array.size(); ++k)
        walk(fp, *array.get(k)->as_table(), fmt::format("{}[{}]", key, k), run_control);
    } else {
      fp.add(key, node_text(node), is_run_control(key, run_control));
    }
  }
}

}  // namespace

void InputFingerprint::add(std::string key, std::string value, bool run_control) {
  entries.push_back({std::move(key), std::move(value), run_control});
}

void InputFingerprint::save(ByteWriter& out) const {
  out.put<std::uint64_t>(entries.size());
  for (const FingerprintEntry& e : entries) {
    out.put_string(e.key);
    out.put_string(e.value);
    out.put<std::uint8_t>(e.run_control ? 1 : 0);
  }
}

InputFingerprint InputFingerprint::load(ByteReader& in) {
  InputFingerprint fp;
  const auto n = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    FingerprintEntry e;
    e.key = in.get_string();
    e.value = in.get_string();
    e.run_control = in.get<std::uint8_t>() != 0;
    fp.entries.push_back(std::move(e));
  }
  return fp;
}

FingerprintComparison compare_fingerprints(const InputFingerprint& checkpoint,
                                           const InputFingerprint& input) {
  std::map<std::string_view, const FingerprintEntry*> in_input;
  for (const FingerprintEntry& e : input.entries) in_input.emplace(e.key, &e);
  std::map<std::string_view, const FingerprintEntry*> in_checkpoint;
  for (const FingerprintEntry& e : checkpoint.entries) in_checkpoint.emplace(e.key, &e);

  FingerprintComparison result;
  // In the checkpoint's order (the derived structure comes first: counts lead the message).
  for (const FingerprintEntry& c : checkpoint.entries) {
    const auto found = in_input.find(c.key);
    const FingerprintEntry* i = found == in_input.end() ? nullptr : found->second;
    if (i && i->value == c.value) continue;
    // The input's build decides what may change on resume; the checkpoint's flag counts only
    // for a key the input no longer has.
    const bool run_control = i ? i->run_control : c.run_control;
    if (run_control)
      result.taken_from_input.push_back(
          i ? fmt::format("{} = {} from the input (checkpoint had {})", c.key, i->value, c.value)
            : fmt::format("{} not in the input (checkpoint had {})", c.key, c.value));
    else
      result.refused.push_back(
          i ? fmt::format("{}: {} in the checkpoint, {} in the input", c.key, c.value, i->value)
            : fmt::format("{}: {} in the checkpoint, not given in the input", c.key, c.value));
  }
  for (const FingerprintEntry& i : input.entries) {
    if (in_checkpoint.count(i.key)) continue;
    if (i.run_control)
      result.taken_from_input.push_back(
          fmt::format("{} = {} from the input (checkpoint had none)", i.key, i.value));
    else
      result.refused.push_back(
          fmt::format("{}: not given in the checkpoint's input, {} in the input", i.key, i.value));
  }
  return result;
}

std::vector<std::string> check_fingerprint(const InputFingerprint& checkpoint,
                                           const InputFingerprint& input,
                                           const std::string& source) {
  FingerprintComparison c = compare_fingerprints(checkpoint, input);
  if (!c.refused.empty()) {
    std::string list;
    for (std::size_t k = 0; k < c.refused.size() && k < kMaxListedDifferences; ++k)
      list += "\n    " + c.refused[k];
    if (c.refused.size() > kMaxListedDifferences)
      list += fmt::format("\n    ... and {} more", c.refused.size() - kMaxListedDifferences);
    throw Error(fmt::format("the checkpoint was written by another input: {} structural "
                            "difference{}:{}",
                            c.refused.size(), c.refused.size() == 1 ? "" : "s", list),
                source,
                "resume with the input that wrote the checkpoint; on a resume only the run "
                "length, dt, the thread count and [output] may change");
  }
  return std::move(c.taken_from_input);
}

void add_system_structure(InputFingerprint& fp, const System& system) {
  const ParticleData& p = system.particles;
  fp.add("particles", fmt::format("{}", p.n_local()));
  std::vector<std::size_t> per_species(static_cast<std::size_t>(system.species.size()), 0);
  for (std::size_t i = 0; i < p.n_local(); ++i)
    if (p.species[i] >= 0 && p.species[i] < system.species.size())
      ++per_species[static_cast<std::size_t>(p.species[i])];
  std::string names;
  for (const Species& s : system.species.all()) names += (names.empty() ? "'" : ", '") + s.name + "'";
  fp.add("species", "[" + names + "]");
  for (int k = 0; k < system.species.size(); ++k) {
    const Species& s = system.species[k];
    const std::string key = "species '" + s.name + "'";
    fp.add(key + " particles", fmt::format("{}", per_species[static_cast<std::size_t>(k)]));
    fp.add(key + " mass", text(s.mass));
    fp.add(key + " radius", text(s.radius));
    fp.add(key + " frozen", text(s.frozen));
    if (s.frozen) {
      fp.add(key + " move_velocity", text(s.move_velocity));
      fp.add(key + " move_start", text(s.move_start));
    }
  }
  const BodyData& b = system.bodies;
  fp.add("rigid bodies", fmt::format("{}", b.size()));
  for (std::size_t t = 0; t < b.type_names.size(); ++t) {
    std::size_t count = 0;
    for (const auto type : b.type) count += static_cast<std::size_t>(type) == t ? 1 : 0;
    fp.add("rigid bodies of type '" + b.type_names[t] + "'", fmt::format("{}", count));
  }
  fp.add("box periodic", fmt::format("[{}, {}, {}]", text(system.box.periodic(0)),
                                     text(system.box.periodic(1)), text(system.box.periodic(2))));
}

void add_toml_values(InputFingerprint& fp, const TomlDocument& doc,
                     const std::vector<std::string_view>& run_control) {
  walk(fp, doc.tree(), "", run_control);
}

}  // namespace mesopart
