#include "mesopart/io/extxyz.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/text_fields.hpp"
#include "mesopart/particles/elements.hpp"

namespace mesopart {

// ---------------------------------------------------------------------------------------------
// Writer
// ---------------------------------------------------------------------------------------------

namespace {

void check_word(const std::string& word, const char* what) {
  const bool bad = word.empty() || std::any_of(word.begin(), word.end(), [](char c) {
                     return std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'';
                   });
  if (bad)
    throw Error(fmt::format("{} '{}' cannot be written to extxyz", what, word), "extxyz",
                "extxyz columns are separated by whitespace: use a name without spaces or quotes");
}

}  // namespace

ExtxyzColumns default_extxyz_columns(const System& system) {
  ExtxyzColumns columns;
  columns.elements = species_elements(system.species);
  columns.omega = columns.orientation = !system.bodies.empty();
  return columns;
}

void write_extxyz_frame(std::ostream& out, const System& system) {
  write_extxyz_frame(out, system, default_extxyz_columns(system));
}

void write_extxyz_frame(std::ostream& out, const System& system, const ExtxyzColumns& columns) {
  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  for (const Species& s : system.species.all()) check_word(s.name, "species name");
  const std::vector<std::string> derived =
      columns.elements.empty() ? species_elements(system.species) : std::vector<std::string>{};
  const std::vector<std::string>& elements = columns.elements.empty() ? derived : columns.elements;
  if (elements.size() < static_cast<std::size_t>(system.species.size()))
    throw Error(fmt::format("{} element symbols for {} species", elements.size(),
                            system.species.size()),
                "extxyz");
  for (const std::string& e : elements) check_word(e, "element symbol");
  const bool given_orientations = columns.orientation && !columns.orientations.empty();
  if (given_orientations && columns.orientations.size() != n)
    throw Error(fmt::format("{} orientations for {} particles", columns.orientations.size(), n),
                "extxyz");

  const Box& box = system.box;
  const Vec3 l = box.lengths();
  // With rigid bodies a column gives each sphere's body index (-1: a free particle), so
  // OVITO or ASE can colour or select whole bodies.
  const bool bodies = !system.bodies.empty();
  const auto tf = [&](int d) { return box.periodic(d) ? 'T' : 'F'; };
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  fmt::format_to(it, "{}\n", n);
  fmt::format_to(it,
                 "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Origin=\"{} {} {}\" "
                 "Properties=id:I:1:species:S:1:pos:R:3:velo:R:3:radius:R:1:mass:R:1:image:I:3{}{}{}"
                 ":species_name:S:1 Time={} Step={} pbc=\"{} {} {}\"\n",
                 l.x, l.y, l.z, box.lo().x, box.lo().y, box.lo().z, bodies ? ":body:I:1" : "",
                 columns.omega ? ":omega:R:3" : "", columns.orientation ? ":orientation:R:4" : "",
                 system.time, system.step, tf(0), tf(1), tf(2));
  for (std::size_t i = 0; i < n; ++i) {
    const int k = p.species[i];
    if (k < 0 || k >= system.species.size())
      throw Error(fmt::format("particle with tag {} has species index {}, but only {} species "
                              "are defined",
                              p.tag[i], k, system.species.size()),
                  "extxyz");
    const Vec3& x = p.x[i];
    const Vec3& v = p.v[i];
    const Image& img = p.image[i];
    fmt::format_to(it, "{} {} {} {} {} {} {} {} {} {} {} {} {}", p.tag[i],
                   elements[static_cast<std::size_t>(k)], x.x, x.y, x.z, v.x, v.y, v.z,
                   p.radius[i], p.mass[i], img[0], img[1], img[2]);
    if (bodies) fmt::format_to(it, " {}", p.body[i]);
    if (columns.omega) {
      const Vec3& w = p.omega[i];
      fmt::format_to(it, " {} {} {}", w.x, w.y, w.z);
    }
    if (columns.orientation) {
      const Quat q = given_orientations ? columns.orientations[i]
                     : p.body[i] >= 0
                         ? system.bodies.orientation[static_cast<std::size_t>(p.body[i])]
                         : Quat::identity();
      fmt::format_to(it, " {} {} {} {}", q.x, q.y, q.z, q.w);
    }
    *it++ = ' ';
    const std::string& name = system.species[k].name;
    buf.append(name.data(), name.data() + name.size());
    *it++ = '\n';
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) throw Error("cannot write extxyz frame (stream error)", "extxyz", "is the disk full?");
}

// ---------------------------------------------------------------------------------------------
// Reader
// ---------------------------------------------------------------------------------------------

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<bool> parse_logical(std::string_view s) {
  const std::string t = lower(s);
  if (t == "t" || t == "true" || t == "1") return true;
  if (t == "f" || t == "false" || t == "0") return false;
  return std::nullopt;
}

struct KeyValue {
  std::string key;
  std::string value;
};

/// Splits the comment line into key=value pairs the way ASE does: values may be "quoted" (with
/// backslash escapes) or {braced}; a bare key without '=' is a true flag.
std::vector<KeyValue> parse_comment_line(std::string_view line, const std::string& where) {
  std::vector<KeyValue> pairs;
  std::size_t k = 0;
  const auto skip_space = [&] {
    while (k < line.size() && is_space(line[k])) ++k;
  };
  const auto read_quoted = [&](const char* what) {
    std::string text;
    ++k;  // opening quote
    while (k < line.size() && line[k] != '"') {
      if (line[k] == '\\' && k + 1 < line.size()) ++k;
      text.push_back(line[k++]);
    }
    if (k >= line.size())
      throw Error(fmt::format("comment line: unterminated quote in {} '{}'", what, text), where);
    ++k;  // closing quote
    return text;
  };
  while (true) {
    skip_space();
    if (k >= line.size()) break;
    KeyValue kv;
    if (line[k] == '"') {
      kv.key = read_quoted("key");
    } else {
      const std::size_t start = k;
      while (k < line.size() && !is_space(line[k]) && line[k] != '=') ++k;
      kv.key = std::string(line.substr(start, k - start));
    }
    if (kv.key.empty())
      throw Error("comment line: '=' without a key before it", where,
                  "the second line must be key=value pairs, e.g. Lattice=\"10 0 0 0 10 0 0 0 10\"");
    skip_space();
    if (k < line.size() && line[k] == '=') {
      ++k;
      skip_space();
      if (k < line.size() && line[k] == '"') {
        kv.value = read_quoted(fmt::format("the value of '{}'", kv.key).c_str());
      } else if (k < line.size() && line[k] == '{') {
        const std::size_t close = line.find('}', k);
        if (close == std::string_view::npos)
          throw Error(fmt::format("comment line: unterminated '{{' in the value of '{}'", kv.key),
                      where);
        kv.value = std::string(line.substr(k + 1, close - k - 1));
        k = close + 1;
      } else {
        const std::size_t start = k;
        while (k < line.size() && !is_space(line[k])) ++k;
        kv.value = std::string(line.substr(start, k - start));
      }
    } else {
      kv.value.assign(1, 'T');  // a bare key is a true flag
    }
    pairs.push_back(std::move(kv));
  }
  return pairs;
}

const KeyValue* find_key(const std::vector<KeyValue>& pairs, std::string_view lower_name) {
  for (const KeyValue& kv : pairs)
    if (lower(kv.key) == lower_name) return &kv;
  return nullptr;
}

std::vector<double> parse_numbers(const KeyValue& kv, std::size_t expected,
                                  const std::string& where) {
  const auto tokens = split_whitespace(kv.value);
  if (tokens.size() != expected)
    throw Error(fmt::format("{}: expected {} numbers, found {} in \"{}\"", kv.key, expected,
                            tokens.size(), kv.value),
                where);
  std::vector<double> numbers(expected);
  for (std::size_t k = 0; k < expected; ++k)
    if (!parse_double(tokens[k], numbers[k]))
      throw Error(fmt::format("{}: cannot read '{}' as a number", kv.key, tokens[k]), where);
  return numbers;
}

/// What a Properties column means to us.
enum class Role {
  id, species, pos, velo, radius, mass, image, omega, momenta, species_name, body, other
};
constexpr std::size_t kRoles = static_cast<std::size_t>(Role::other);

struct Column {
  std::string name;
  char type = 'R';        ///< S, R, I or L
  int n_cols = 1;         ///< fields this property spans
  std::size_t first = 0;  ///< index of its first field on an atom line
  Role role = Role::other;
};

Role role_of(const std::string& name) {
  const std::string n = lower(name);
  if (n == "id") return Role::id;
  // OVITO also calls the type column type:I:1 or atom_types:I:1.
  if (n == "species" || n == "element" || n == "symbol" || n == "symbols" || n == "type" ||
      n == "atom_types")
    return Role::species;
  if (n == "pos" || n == "position" || n == "positions") return Role::pos;
  if (n == "velo" || n == "vel" || n == "velocity" || n == "velocities") return Role::velo;
  if (n == "radius" || n == "radii") return Role::radius;
  if (n == "mass" || n == "masses") return Role::mass;
  if (n == "image" || n == "map_shift") return Role::image;  // map_shift: OVITO's name
  // omega: OVITO's name of its Angular Velocity property.
  if (n == "omega" || n == "angular_velocity" || n == "angular_velocities") return Role::omega;
  if (n == "momenta" || n == "momentum") return Role::momenta;  // ASE's name: m v
  if (n == "species_name") return Role::species_name;
  if (n == "body") return Role::body;
  return Role::other;
}

struct Layout {
  std::vector<Column> columns;
  std::size_t n_fields = 0;
  std::string properties_text;  ///< as written in the file, for error messages
  /// Index into `columns` of each Role except `other`, or -1 (indices, not pointers, so a
  /// copied Layout stays valid).
  std::array<int, kRoles> role_index = [] {
    std::array<int, kRoles> a{};
    a.fill(-1);
    return a;
  }();
  const Column* column(Role r) const {
    const int k = role_index[static_cast<std::size_t>(r)];
    return k < 0 ? nullptr : &columns[static_cast<std::size_t>(k)];
  }
};

Layout parse_properties(const std::string& text, const std::string& where) {
  Layout layout;
  layout.properties_text = text;
  std::vector<std::string_view> parts;
  std::string_view rest(text);
  while (true) {
    const std::size_t colon = rest.find(':');
    parts.push_back(rest.substr(0, colon));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  if (parts.size() % 3 != 0)
    throw Error(fmt::format("Properties: expected name:type:ncols triples, found {} fields in "
                            "'{}'",
                            parts.size(), text),
                where, "e.g. Properties=species:S:1:pos:R:3");
  for (std::size_t k = 0; k < parts.size(); k += 3) {
    Column c;
    c.name = std::string(parts[k]);
    if (c.name.empty())
      throw Error(fmt::format("Properties: empty column name in '{}'", text), where);
    const std::string type(parts[k + 1]);
    const char type_letter =
        type.size() == 1 ? static_cast<char>(std::toupper(static_cast<unsigned char>(type[0])))
                         : '?';
    if (std::string_view("SRIL").find(type_letter) == std::string_view::npos)
      throw Error(fmt::format("Properties: column '{}' has type '{}'; the types are S, R, I and L",
                              c.name, type),
                  where);
    c.type = type_letter;
    if (!parse_int(parts[k + 2], c.n_cols) || c.n_cols < 1)
      throw Error(fmt::format("Properties: column '{}' has column count '{}'; it must be a "
                              "positive integer",
                              c.name, parts[k + 2]),
                  where);
    c.first = layout.n_fields;
    layout.n_fields += static_cast<std::size_t>(c.n_cols);
    c.role = role_of(c.name);
    layout.columns.push_back(std::move(c));
  }

  struct Expect {
    std::string_view types;
    int n_cols;
  };
  const Expect expect[kRoles] = {{"I", 1}, {"SI", 1}, {"R", 3}, {"R", 3}, {"R", 1}, {"R", 1},
                                 {"I", 3}, {"R", 3}, {"R", 3}, {"S", 1}, {"I", 1}};
  for (std::size_t index = 0; index < layout.columns.size(); ++index) {
    const Column& c = layout.columns[index];
    if (c.role == Role::other) continue;
    const auto r = static_cast<std::size_t>(c.role);
    if (const Column* previous = layout.column(c.role))
      throw Error(fmt::format("Properties: columns '{}' and '{}' both give the {}", previous->name,
                              c.name, c.role == Role::species ? "species" : "same property"),
                  where);
    if (expect[r].types.find(c.type) == std::string_view::npos || c.n_cols != expect[r].n_cols)
      throw Error(fmt::format("Properties: column '{}' must be {}:{}, found {}:{}", c.name,
                              expect[r].types.substr(0, 1), expect[r].n_cols, c.type, c.n_cols),
                  where);
    layout.role_index[r] = static_cast<int>(index);
  }
  if (layout.column(Role::pos) == nullptr)
    throw Error(fmt::format("Properties: no 'pos' column in '{}'", text), where,
                "positions are required: add pos:R:3");
  if (layout.column(Role::species) == nullptr)
    throw Error(
        fmt::format("Properties: no 'species' column in '{}'", text), where,
        "a species:S:1 column is required (element, symbol, type and atom_types are accepted too)");
  return layout;
}

}  // namespace

ExtxyzReader::ExtxyzReader(const std::string& path) : path_(path), in_(path) {
  if (!in_)
    throw Error(fmt::format("cannot open extxyz file: {}", std::strerror(errno)), path,
                "check the path");
}

std::string ExtxyzReader::where() const {
  return where(line_number_);
}
std::string ExtxyzReader::where(std::size_t line) const {
  return fmt::format("{}:{}", path_, line);
}

bool ExtxyzReader::read_line(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool ExtxyzReader::next(Frame& frame) {
  std::string line;
  // Blank lines between or after frames are tolerated; the end of the file ends the reading.
  do {
    if (!read_line(line)) return false;
  } while (split_whitespace(line).empty());
  const std::size_t first_line = line_number_;

  const auto count_tokens = split_whitespace(line);
  std::uint64_t n_atoms = 0;
  if (count_tokens.size() != 1 || !parse_int(count_tokens[0], n_atoms))
    throw Error(fmt::format("expected the number of atoms on the first line of a frame, found "
                            "'{}'",
                            line),
                where());

  if (!read_line(line))
    throw Error(
        "file ends after the atom count: the comment line (Lattice=..., Properties=...) "
        "is missing",
        where(line_number_ + 1));
  const std::vector<KeyValue> pairs = parse_comment_line(line, where());

  // Box: Lattice (required, orthorhombic), Origin (default 0), pbc (default all periodic).
  const KeyValue* lattice_kv = find_key(pairs, "lattice");
  if (lattice_kv == nullptr)
    throw Error("no Lattice key on the comment line: the box is unknown", where(),
                "add Lattice=\"Lx 0 0 0 Ly 0 0 0 Lz\" (and Origin=\"x y z\" if the box does not "
                "start at 0)");
  const std::vector<double> cell = parse_numbers(*lattice_kv, 9, where());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c && cell[static_cast<std::size_t>(3 * r + c)] != 0.0)
        throw Error(fmt::format("Lattice: only orthorhombic cells are supported, but cell vector "
                                "{} has component {} = {}",
                                r + 1, "xyz"[c], cell[static_cast<std::size_t>(3 * r + c)]),
                    where());
  const Vec3 lengths{cell[0], cell[4], cell[8]};
  for (int d = 0; d < 3; ++d)
    if (!(lengths[d] > 0.0) || !std::isfinite(lengths[d]))
      throw Error(
          fmt::format("Lattice: the {} length is {}; it must be positive", "xyz"[d], lengths[d]),
          where());
  Vec3 origin{0, 0, 0};
  if (const KeyValue* kv = find_key(pairs, "origin")) {
    const std::vector<double> o = parse_numbers(*kv, 3, where());
    origin = {o[0], o[1], o[2]};
  }
  std::array<bool, 3> periodic{true, true, true};
  if (const KeyValue* kv = find_key(pairs, "pbc")) {
    const auto tokens = split_whitespace(kv->value);
    if (tokens.size() != 1 && tokens.size() != 3)
      throw Error(fmt::format("pbc: expected 3 flags (T or F), found \"{}\"", kv->value), where());
    for (std::size_t d = 0; d < 3; ++d) {
      const auto flag = parse_logical(tokens[tokens.size() == 1 ? 0 : d]);
      if (!flag)
        throw Error(
            fmt::format("pbc: cannot read '{}' as T or F", tokens[tokens.size() == 1 ? 0 : d]),
            where());
      periodic[d] = *flag;
    }
  }
  try {
    frame.box = Box(origin, origin + lengths, periodic);
  } catch (const Error& e) {
    throw Error(fmt::format("Lattice/Origin: {}", e.message()), where());
  }

  frame.step = 0;
  if (const KeyValue* kv = find_key(pairs, "step"))
    if (!parse_int(kv->value, frame.step))
      throw Error(fmt::format("Step: cannot read '{}' as a non-negative integer", kv->value),
                  where());
  frame.time = 0.0;
  if (const KeyValue* kv = find_key(pairs, "time"))
    if (!parse_double(kv->value, frame.time))
      throw Error(fmt::format("Time: cannot read '{}' as a number", kv->value), where());

  // ASE's default when Properties is absent.
  const KeyValue* properties_kv = find_key(pairs, "properties");
  const Layout layout =
      parse_properties(properties_kv ? properties_kv->value : "species:S:1:pos:R:3", where());
  const auto column_of = [&](Role r) { return layout.column(r); };

  frame.has_id = column_of(Role::id) != nullptr;
  frame.has_velocity = column_of(Role::velo) != nullptr;
  frame.has_radius = column_of(Role::radius) != nullptr;
  frame.has_mass = column_of(Role::mass) != nullptr;
  frame.has_image = column_of(Role::image) != nullptr;
  frame.has_omega = column_of(Role::omega) != nullptr;
  frame.has_momenta = column_of(Role::momenta) != nullptr;
  frame.has_species_name = column_of(Role::species_name) != nullptr;
  frame.has_body = column_of(Role::body) != nullptr;
  frame.where = where();
  frame.other_columns.clear();
  for (const Column& c : layout.columns)
    if (c.role == Role::other) frame.other_columns.push_back(c.name);
  frame.omega.clear();
  frame.momenta.clear();
  frame.id.clear();
  frame.species.clear();
  frame.x.clear();
  frame.v.clear();
  frame.radius.clear();
  frame.mass.clear();
  frame.image.clear();
  frame.body.clear();
  // A corrupt count must not trigger a huge allocation before the lines prove it.
  const std::size_t reserve = static_cast<std::size_t>(std::min<std::uint64_t>(n_atoms, 1u << 20));
  frame.species.reserve(reserve);
  frame.x.reserve(reserve);

  for (std::uint64_t atom = 0; atom < n_atoms; ++atom) {
    if (!read_line(line))
      throw Error(fmt::format("file ends after {} of the {} atom lines of the frame that starts "
                              "at line {}",
                              atom, n_atoms, first_line),
                  where(line_number_ + 1), "the file is truncated or the atom count is wrong");
    const auto fields = split_whitespace(line);
    if (fields.size() != layout.n_fields)
      throw Error(fmt::format("expected {} columns (Properties={}), found {}", layout.n_fields,
                              layout.properties_text, fields.size()),
                  where());

    const auto bad_field = [&](const Column& c, std::size_t field, const char* what) {
      return Error(fmt::format("column '{}' (field {} of {}): cannot read '{}' as {}", c.name,
                               field + 1, layout.n_fields, fields[field], what),
                   where());
    };
    const auto real = [&](const Column& c, int k) {
      const std::size_t field = c.first + static_cast<std::size_t>(k);
      double value = 0;
      if (!parse_double(fields[field], value)) throw bad_field(c, field, "a real number");
      return value;
    };
    const auto integer = [&](const Column& c, int k) {
      const std::size_t field = c.first + static_cast<std::size_t>(k);
      std::int64_t value = 0;
      if (!parse_int(fields[field], value)) throw bad_field(c, field, "an integer");
      return value;
    };
    const auto vec3 = [&](const Column& c) { return Vec3{real(c, 0), real(c, 1), real(c, 2)}; };

    // Check the columns we do not use too, so a damaged line is never half accepted.
    for (const Column& c : layout.columns) {
      if (c.role != Role::other) continue;
      for (int k = 0; k < c.n_cols; ++k) {
        const std::size_t field = c.first + static_cast<std::size_t>(k);
        if (c.type == 'R') real(c, k);
        if (c.type == 'I') integer(c, k);
        if (c.type == 'L' && !parse_logical(fields[field]))
          throw bad_field(c, field, "a logical (T or F)");
      }
    }

    const Column& species = *column_of(Role::species);
    if (species.type == 'I') integer(species, 0);
    // The species_name column (ours) names the species; the species column then holds the
    // element symbols written for ASE.
    const Column* name = column_of(Role::species_name);
    frame.species.emplace_back(fields[(name ? *name : species).first]);
    // nan or inf would reach Box::wrap, whose image count of them is undefined.
    const Column& pos = *column_of(Role::pos);
    frame.x.push_back(vec3(pos));
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(frame.x.back()[k]))
        throw bad_field(pos, pos.first + static_cast<std::size_t>(k), "a finite coordinate");
    if (frame.has_id) frame.id.push_back(integer(*column_of(Role::id), 0));
    if (frame.has_velocity) frame.v.push_back(vec3(*column_of(Role::velo)));
    if (frame.has_radius) frame.radius.push_back(real(*column_of(Role::radius), 0));
    if (frame.has_mass) frame.mass.push_back(real(*column_of(Role::mass), 0));
    if (frame.has_omega) frame.omega.push_back(vec3(*column_of(Role::omega)));
    if (frame.has_momenta) frame.momenta.push_back(vec3(*column_of(Role::momenta)));
    if (frame.has_body) frame.body.push_back(integer(*column_of(Role::body), 0));
    if (frame.has_image) {
      const Column& c = *column_of(Role::image);
      Image img{};
      for (int k = 0; k < 3; ++k) {
        const std::int64_t value = integer(c, k);
        if (value < std::numeric_limits<std::int32_t>::min() ||
            value > std::numeric_limits<std::int32_t>::max())
          throw bad_field(c, c.first + static_cast<std::size_t>(k), "a 32-bit image counter");
        img[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(value);
      }
      frame.image.push_back(img);
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Frame -> System
// ---------------------------------------------------------------------------------------------

System system_from_frame(const Frame& frame, SpeciesTable& species) {
  const std::string where = frame.where.empty() ? std::string("extxyz frame") : frame.where;
  const std::size_t n = frame.x.size();
  const auto check_size = [&](bool present, std::size_t size, const char* name) {
    if (present && size != n)
      throw Error(fmt::format("frame has {} positions but {} entries of '{}'", n, size, name),
                  where);
  };
  check_size(true, frame.species.size(), "species");
  check_size(frame.has_id, frame.id.size(), "id");
  check_size(frame.has_velocity, frame.v.size(), "velo");
  check_size(frame.has_radius, frame.radius.size(), "radius");
  check_size(frame.has_mass, frame.mass.size(), "mass");
  check_size(frame.has_image, frame.image.size(), "image");
  check_size(frame.has_omega, frame.omega.size(), "omega");
  check_size(frame.has_momenta, frame.momenta.size(), "momenta");

  System system;
  system.box = frame.box;
  system.step = frame.step;
  system.time = frame.time;

  // A file of element symbols only (ASE's, or ours read without the species_name column) still
  // finds a species whose element is the symbol, when exactly one species has it.
  const std::vector<std::string> elements = species_elements(species);
  const auto by_element = [&](const std::string& symbol) {
    int found = -1;
    for (std::size_t k = 0; k < elements.size(); ++k)
      if (elements[k] == symbol) {
        if (found >= 0) return -1;
        found = static_cast<int>(k);
      }
    return found;
  };
  std::unordered_map<std::string, int> species_index;
  std::unordered_set<std::int64_t> seen_ids;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& name = frame.species[i];
    auto found = species_index.find(name);
    if (found == species_index.end()) {
      int k = species.find(name);
      if (k < 0 && !frame.has_species_name) k = by_element(name);
      if (k < 0) {
        Species s;
        s.name = name;
        k = species.add(s);
      }
      found = species_index.emplace(name, k).first;
    }
    const int k = found->second;
    const std::int64_t tag = frame.has_id ? frame.id[i] : static_cast<std::int64_t>(i);
    if (tag < 0)
      throw Error(
          fmt::format("particle {} of the frame has id {}; ids must be non-negative", i, tag),
          where);
    if (!seen_ids.insert(tag).second)
      throw Error(fmt::format("id {} appears twice in the frame", tag), where,
                  "every particle needs its own id");
    const double mass = frame.has_mass ? frame.mass[i] : species[k].mass;
    const double radius = frame.has_radius ? frame.radius[i] : species[k].radius;
    Vec3 v{};
    if (frame.has_momenta) {
      if (!(mass > 0.0) || !std::isfinite(mass))
        throw Error(fmt::format("particle {} (id {}) has momenta but mass {}: the velocity "
                                "p / m is undefined",
                                i, tag, mass),
                    where, "give the particle a positive mass (masses column or [[species]] mass)");
      v = frame.momenta[i] / mass;
    }
    if (frame.has_velocity) {
      // Both columns: velo is used, and momenta must say the same (else one of them is stale).
      if (frame.has_momenta) {
        const Vec3 p = frame.v[i] * mass;
        const Vec3 d = p - frame.momenta[i];
        const double scale = std::max(norm(p), norm(frame.momenta[i]));
        if (norm(d) > 1e-9 * scale)
          throw Error(fmt::format("particle {} (id {}): momenta ({}, {}, {}) is not mass {} "
                                  "times velo ({}, {}, {})",
                                  i, tag, frame.momenta[i].x, frame.momenta[i].y,
                                  frame.momenta[i].z, mass, frame.v[i].x, frame.v[i].y,
                                  frame.v[i].z),
                      where, "give the velocities once: either velo or momenta");
      }
      v = frame.v[i];
    }
    Vec3 x = frame.x[i];
    Image image = frame.has_image ? frame.image[i] : Image{0, 0, 0};
    // Wrapping adds the box lengths crossed to the image; more than a 32-bit counter holds
    // (or a position that is not finite) is refused rather than overflowed.
    for (int d = 0; d < 3; ++d) {
      if (!system.box.periodic(d)) continue;
      const double crossed =
          std::floor((x[d] - system.box.lo()[d]) / system.box.length(d)) + image[d];
      if (!(std::abs(crossed) <= std::numeric_limits<std::int32_t>::max()))
        throw Error(fmt::format("particle {} of the frame is at {} = {}, {:.6g} box lengths from "
                                "the box: more than its 32-bit image counter holds",
                                i, "xyz"[d], x[d], crossed),
                    "extxyz frame", "check the positions and the Lattice");
    }
    system.box.wrap(x, image);
    const std::size_t index = system.particles.add(x, v, mass, radius, k, tag);
    system.particles.image[index] = image;
    if (frame.has_omega) system.particles.omega[index] = frame.omega[i];
  }
  system.species = species;
  return system;
}

}  // namespace mesopart
