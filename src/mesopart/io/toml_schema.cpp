#include "mesopart/io/toml_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "mesopart/core/error.hpp"

namespace mesopart {

// ---------------------------------------------------------------------------------------------
// Range and suggestions

bool Range::contains(double value) const {
  if (min && (min_inclusive ? value < *min : value <= *min)) return false;
  if (max && (max_inclusive ? value > *max : value >= *max)) return false;
  return true;
}

std::string Range::describe() const {
  if (min && max)
    return fmt::format("must be in {}{}, {}{}", min_inclusive ? '[' : '(', *min, *max,
                       max_inclusive ? ']' : ')');
  if (min) return fmt::format("must be {} {}", min_inclusive ? ">=" : ">", *min);
  if (max) return fmt::format("must be {} {}", max_inclusive ? "<=" : "<", *max);
  return {};
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string nearest_word(std::string_view word, const std::vector<std::string>& candidates) {
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  std::string best;
  int best_distance = limit + 1;
  for (const std::string& c : candidates) {
    const int dist = edit_distance(word, c);
    // A distance as long as both words means nothing is shared: no suggestion ("zz" -> "x").
    const int longest = static_cast<int>(std::max(word.size(), c.size()));
    if (dist < best_distance && dist < longest && c != word) {
      best_distance = dist;
      best = c;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Document

struct TomlDocument::State {
  std::string name;
  toml::table root;
  /// Nodes that were read (values, tables, arrays of tables and their element tables).
  std::unordered_set<const toml::node*> used;
  /// Keys the reader asked for, per table, in the order it asked (for suggestions).
  std::unordered_map<const toml::table*, std::vector<std::string>> known;

  void make_known(const toml::table* t, std::string_view key) {
    if (!t) return;
    auto& keys = known[t];
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.emplace_back(key);
  }
};

namespace {

std::string at(const std::string& file, std::uint32_t line, const std::string& key) {
  std::string w = file;
  if (line > 0) w += fmt::format(":{}", line);
  if (!key.empty()) w += ":" + key;
  return w;
}

std::string join_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + fmt::format("'{}'", w);
  return s;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return n.is_array_of_tables() ? "an array of tables" : "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

/// The value as the user would write it, for messages.
std::string show(const toml::node& n) {
  if (const auto* v = n.as_integer()) return fmt::format("{}", v->get());
  if (const auto* v = n.as_floating_point()) return fmt::format("{}", v->get());
  if (const auto* v = n.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = n.as_string()) return fmt::format("\"{}\"", v->get());
  if (const auto* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < a->size(); ++k) s += (k ? ", " : "") + show(*a->get(k));
    return s + "]";
  }
  if (n.is_table()) return "{...}";
  std::ostringstream out;
  n.visit([&](const auto& x) { out << x; });
  return out.str();
}

struct Unread {
  std::uint32_t line;
  std::string full_key;
  std::string key;
  const toml::node* node;
  const toml::table* parent;
};

void collect_unread(const TomlDocument::State& state, const toml::table& t, const std::string& path,
                    std::vector<Unread>& out) {
  for (auto&& [k, node] : t) {
    const std::string full = join_path(path, k.str());
    if (!state.used.count(&node)) {
      std::uint32_t line = k.source().begin.line;
      if (line == 0) line = node.source().begin.line;
      out.push_back({line, full, std::string(k.str()), &node, &t});
      continue;
    }
    if (const auto* sub = node.as_table()) {
      collect_unread(state, *sub, full, out);
    } else if (node.is_array_of_tables()) {
      const auto& arr = *node.as_array();
      for (std::size_t i = 0; i < arr.size(); ++i)
        collect_unread(state, *arr.get(i)->as_table(), fmt::format("{}[{}]", full, i), out);
    }
  }
}

[[noreturn]] void throw_unknown(const TomlDocument::State& state, const Unread& u,
                                const std::string& wanted = {}) {
  const auto found = state.known.find(u.parent);
  const std::vector<std::string> none;
  const std::vector<std::string>& known = found == state.known.end() ? none : found->second;
  const std::string suggestion = wanted.empty() ? nearest_word(u.key, known) : wanted;
  std::string message = u.node->is_table() ? fmt::format("unknown table [{}]", u.full_key)
                        : u.node->is_array_of_tables()
                            ? fmt::format("unknown table [[{}]]", u.full_key)
                            : fmt::format("unknown key '{}'", u.full_key);
  if (!suggestion.empty()) message += fmt::format(", did you mean '{}'?", suggestion);
  const std::string hint = known.empty() ? "this table takes no keys here"
                                         : fmt::format("known keys here: {}", quoted_list(known));
  throw Error(message, at(state.name, u.line, u.full_key), hint);
}

}  // namespace

TomlDocument::TomlDocument(std::unique_ptr<State> state) : state_(std::move(state)) {}
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;
TomlDocument::~TomlDocument() = default;

TomlDocument TomlDocument::from_string(std::string_view text, std::string name) {
  auto state = std::make_unique<State>();
  state->name = std::move(name);
  try {
    state->root = toml::parse(text, state->name);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw Error(fmt::format("TOML syntax error: {}", e.description()),
                fmt::format("{}:{}:{}", state->name, begin.line, begin.column),
                "see https://toml.io for the syntax");
  }
  return TomlDocument(std::move(state));
}

TomlDocument TomlDocument::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open input file '{}'", path), path);
  std::ostringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

const std::string& TomlDocument::name() const {
  return state_->name;
}

const toml::table& TomlDocument::tree() const {
  return state_->root;
}

TomlTable TomlDocument::root() const {
  return TomlTable(state_.get(), &state_->root, "");
}

void TomlDocument::finish() const {
  root().finish();
}

// ---------------------------------------------------------------------------------------------
// Table: lookup and locations

std::string TomlTable::key_path(std::string_view key) const {
  return join_path(path_, key);
}

bool TomlTable::has(std::string_view key) const {
  doc_->make_known(table_, key);
  return table_ && table_->get(key) != nullptr;
}

const toml::node* TomlTable::lookup(std::string_view key) const {
  doc_->make_known(table_, key);
  if (!table_) return nullptr;
  const toml::node* n = table_->get(key);
  if (n) doc_->used.insert(n);
  return n;
}

std::string TomlTable::where() const {
  return at(doc_->name, table_ ? table_->source().begin.line : 0, path_);
}

std::string TomlTable::where(std::string_view key) const {
  std::uint32_t line = 0;
  if (table_) {
    const toml::node* n = table_->get(key);
    // An absent key of the root has no line of its own; "file:1:key" would mislead.
    line = n ? n->source().begin.line : (path_.empty() ? 0 : table_->source().begin.line);
  }
  return at(doc_->name, line, key_path(key));
}

void TomlTable::fail(std::string_view key, const std::string& message,
                     const std::string& hint) const {
  throw Error(message, where(key), hint);
}

void TomlTable::missing(std::string_view key) const {
  // A near-miss spelling of the key is the likelier mistake: report it rather than the gap.
  if (table_)
    for (auto&& [k, node] : *table_) {
      if (doc_->used.count(&node)) continue;
      if (nearest_word(k.str(), {std::string(key)}) == key) {
        std::uint32_t line = k.source().begin.line;
        if (line == 0) line = node.source().begin.line;
        throw_unknown(*doc_, {line, key_path(k.str()), std::string(k.str()), &node, table_},
                      std::string(key));
      }
    }
  fail(key, fmt::format("missing required key '{}'", key_path(key)),
       path_.empty() ? std::string{} : fmt::format("add {} = ... to [{}]", key, path_));
}

void TomlTable::forbid(std::string_view key, std::string_view reason) const {
  if (!table_) return;
  const toml::node* n = table_->get(key);
  if (!n) return;
  doc_->used.insert(n);
  fail(key, fmt::format("'{}' is not allowed here: {}", key_path(key), reason));
}

void TomlTable::finish() const {
  if (!table_) return;
  std::vector<Unread> unread;
  collect_unread(*doc_, *table_, path_, unread);
  if (unread.empty()) return;
  std::stable_sort(unread.begin(), unread.end(),
                   [](const Unread& a, const Unread& b) { return a.line < b.line; });
  throw_unknown(*doc_, unread.front());
}

// ---------------------------------------------------------------------------------------------
// Typed values

namespace {

struct Reader {
  const TomlTable& table;
  std::string_view key;
  std::string where;

  [[noreturn]] void wrong_type(const toml::node& n, std::string_view expected,
                               const std::string& hint = {}) const {
    throw Error(fmt::format("{} = {} has the wrong type: expected {}, got {}", table.key_path(key),
                            show(n), expected, type_name(n)),
                where, hint);
  }
  [[noreturn]] void out_of_range(const std::string& name, const std::string& value,
                                 const std::string& rule) const {
    throw Error(fmt::format("{} = {} is out of range: {}", name, value, rule), where);
  }
  void check_range(double value, const Range& range, const std::string& name,
                   const std::string& text) const {
    if (!range.contains(value)) out_of_range(name, text, range.describe());
  }

  double number(const toml::node& n, const Range& range, const std::string& name) const {
    double value = 0;
    if (const auto* f = n.as_floating_point())
      value = f->get();
    else if (const auto* i = n.as_integer())
      value = static_cast<double>(i->get());
    else
      wrong_type(n, "a number");
    if (!std::isfinite(value)) out_of_range(name, show(n), "must be a finite number");
    check_range(value, range, name, show(n));
    return value;
  }
  std::int64_t integer(const toml::node& n, const Range& range, const std::string& name) const {
    const auto* i = n.as_integer();
    if (!i) {
      const auto* f = n.as_floating_point();
      wrong_type(n, "an integer",
                 f && std::isfinite(f->get()) && f->get() == std::floor(f->get())
                     ? fmt::format("write it without a decimal point: {} = {}", key,
                                   static_cast<long long>(f->get()))
                     : std::string{});
    }
    check_range(static_cast<double>(i->get()), range, name, show(n));
    return i->get();
  }
  const toml::array& array(const toml::node& n, std::string_view expected) const {
    const auto* a = n.as_array();
    if (!a) wrong_type(n, expected);
    return *a;
  }
};

template <class T>
T extract(const Reader& rd, const toml::node& n, const Range& range) {
  const std::string name = rd.table.key_path(rd.key);
  if constexpr (std::is_same_v<T, double>) {
    return rd.number(n, range, name);
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return rd.integer(n, range, name);
  } else if constexpr (std::is_same_v<T, int>) {
    Range r = range;
    constexpr double lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
    if (!r.min || *r.min < lo) {
      r.min = lo;
      r.min_inclusive = true;
    }
    if (!r.max || *r.max > hi) {
      r.max = hi;
      r.max_inclusive = true;
    }
    return static_cast<int>(rd.integer(n, r, name));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    // Unsigned means "count": negative values are out of range whatever the caller asked.
    const std::int64_t v = rd.integer(n, range, name);
    if (v < 0) rd.out_of_range(name, show(n), "must be >= 0");
    return static_cast<std::uint64_t>(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    const auto* b = n.as_boolean();
    if (!b) rd.wrong_type(n, "a boolean (true or false)");
    return b->get();
  } else if constexpr (std::is_same_v<T, std::string>) {
    const auto* s = n.as_string();
    if (!s) rd.wrong_type(n, "a string");
    return s->get();
  } else if constexpr (std::is_same_v<T, Vec3>) {
    const auto& a = rd.array(n, "an array of 3 numbers");
    if (a.size() != 3) rd.wrong_type(n, "an array of 3 numbers", "e.g. [10.0, 10.0, 10.0]");
    Vec3 v;
    for (int d = 0; d < 3; ++d) {
      if (!a.get(d)->is_number()) rd.wrong_type(n, "an array of 3 numbers");
      v[d] = rd.number(*a.get(d), range, fmt::format("{}[{}]", name, d));
    }
    return v;
  } else if constexpr (std::is_same_v<T, std::array<bool, 3>>) {
    const auto& a = rd.array(n, "an array of 3 booleans");
    if (a.size() != 3) rd.wrong_type(n, "an array of 3 booleans", "e.g. [true, true, false]");
    std::array<bool, 3> v{};
    for (int d = 0; d < 3; ++d) {
      const auto* b = a.get(d)->as_boolean();
      if (!b) rd.wrong_type(n, "an array of 3 booleans");
      v[d] = b->get();
    }
    return v;
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    const auto& a = rd.array(n, "an array of numbers");
    std::vector<double> v;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!a.get(k)->is_number()) rd.wrong_type(n, "an array of numbers");
      v.push_back(rd.number(*a.get(k), range, fmt::format("{}[{}]", name, k)));
    }
    return v;
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    if (const auto* single = n.as_string()) return std::vector<std::string>{single->get()};
    const auto& a = rd.array(n, "a string or an array of strings");
    std::vector<std::string> v;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const auto* s = a.get(k)->as_string();
      if (!s) rd.wrong_type(n, "a string or an array of strings");
      v.push_back(s->get());
    }
    return v;
  } else {
    static_assert(sizeof(T) == 0, "unsupported TOML value type");
  }
}

}  // namespace

template <class T>
std::optional<T> TomlTable::find(std::string_view key, const Range& range) const {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  return extract<T>(Reader{*this, key, where(key)}, *n, range);
}

template <class T>
T TomlTable::required(std::string_view key, const Range& range) const {
  auto value = find<T>(key, range);
  if (!value) missing(key);
  return std::move(*value);
}

template <class T>
T TomlTable::optional(std::string_view key, const T& fallback, const Range& range) const {
  auto value = find<T>(key, range);
  return value ? std::move(*value) : fallback;
}

#define MESOPART_TOML_INSTANTIATE(T)                                                  \
  template std::optional<T> TomlTable::find<T>(std::string_view, const Range&) const; \
  template T TomlTable::required<T>(std::string_view, const Range&) const;            \
  template T TomlTable::optional<T>(std::string_view, const T&, const Range&) const;

MESOPART_TOML_INSTANTIATE(double)
MESOPART_TOML_INSTANTIATE(std::int64_t)
MESOPART_TOML_INSTANTIATE(int)
MESOPART_TOML_INSTANTIATE(std::uint64_t)
MESOPART_TOML_INSTANTIATE(bool)
MESOPART_TOML_INSTANTIATE(std::string)
MESOPART_TOML_INSTANTIATE(Vec3)
using BoolTriple = std::array<bool, 3>;
MESOPART_TOML_INSTANTIATE(BoolTriple)
using DoubleList = std::vector<double>;
MESOPART_TOML_INSTANTIATE(DoubleList)
using StringList = std::vector<std::string>;
MESOPART_TOML_INSTANTIATE(StringList)
#undef MESOPART_TOML_INSTANTIATE

// ---------------------------------------------------------------------------------------------
// Choices and sub-tables

namespace {

std::string check_choice(const TomlTable& t, std::string_view key, const std::string& value,
                         const std::vector<std::string>& choices) {
  const std::vector<std::string>& names = choices;
  if (std::find(names.begin(), names.end(), value) != names.end()) return value;
  std::string list;
  for (const auto& c : names) list += (list.empty() ? "" : ", ") + fmt::format("\"{}\"", c);
  const std::string near = nearest_word(value, names);
  t.fail(key,
         fmt::format("{} = \"{}\" is not a valid choice: must be one of {}", t.key_path(key), value,
                     list),
         near.empty() ? std::string{} : fmt::format("did you mean \"{}\"?", near));
}

}  // namespace

std::string TomlTable::required_choice(std::string_view key,
                                       const std::vector<std::string>& choices) const {
  return check_choice(*this, key, required<std::string>(key), choices);
}

std::string TomlTable::optional_choice(std::string_view key, std::string_view fallback,
                                       const std::vector<std::string>& choices) const {
  const auto value = find<std::string>(key);
  return value ? check_choice(*this, key, *value, choices) : std::string(fallback);
}

TomlTable TomlTable::table(std::string_view key) const {
  const toml::node* n = lookup(key);
  if (!n) return TomlTable(doc_, nullptr, key_path(key));
  const auto* t = n->as_table();
  if (!t)
    throw Error(fmt::format("{} has the wrong type: expected a table ([{}]), got {}", key_path(key),
                            key_path(key), type_name(*n)),
                where(key));
  return TomlTable(doc_, t, key_path(key));
}

TomlTable TomlTable::required_table(std::string_view key) const {
  TomlTable t = table(key);
  if (!t.present()) {
    // A misspelt table header is the likelier mistake: report it rather than the gap.
    if (table_)
      for (auto&& [k, node] : *table_)
        if (!doc_->used.count(&node) && node.is_table() &&
            nearest_word(k.str(), {std::string(key)}) == key)
          throw_unknown(
              *doc_,
              {node.source().begin.line, key_path(k.str()), std::string(k.str()), &node, table_},
              std::string(key));
    throw Error(fmt::format("missing required table [{}]", key_path(key)),
                at(doc_->name, 0, key_path(key)));
  }
  return t;
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) const {
  const toml::node* n = lookup(key);
  std::vector<TomlTable> out;
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a || !(a->empty() || a->is_array_of_tables()))
    throw Error(fmt::format("{} has the wrong type: expected an array of tables ([[{}]]), got {}",
                            key_path(key), key_path(key), type_name(*n)),
                where(key));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node* element = a->get(i);
    doc_->used.insert(element);
    out.push_back(TomlTable(doc_, element->as_table(), fmt::format("{}[{}]", key_path(key), i)));
  }
  return out;
}

}  // namespace mesopart
