#include "mesopart/io/lammps_data.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <unordered_map>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/text_fields.hpp"

namespace mesopart {

namespace {

constexpr const char* kFix =
    "mesopart reads LAMMPS data files of atom_style atomic, sphere, charge, molecular or full "
    "(write_data, ASE, MDAnalysis)";

/// Where an atom style keeps what mesopart reads: the type, the first coordinate, the charge
/// (-1: none) and the column count without image flags; `sphere`: diameter and density in
/// columns 2 and 3. The molecule id of molecular and full (MDAnalysis writes these) is not read.
struct AtomStyle {
  std::string_view name;
  std::size_t type, x;
  int charge;
  std::size_t base;
  bool sphere;
};
constexpr AtomStyle kStyles[] = {
    {"atomic", 1, 2, -1, 5, false},   {"sphere", 1, 4, -1, 7, true},
    {"charge", 1, 3, 2, 6, false},    {"molecular", 2, 3, -1, 6, false},
    {"full", 2, 4, 3, 7, false},
};
const AtomStyle* find_style(std::string_view name) {
  for (const AtomStyle& s : kStyles)
    if (s.name == name) return &s;
  return nullptr;
}

/// The lines of the file, with comments ('#' onward) kept apart: the Atoms header's comment is
/// the atom style.
struct Line {
  std::string text, comment;
  std::size_t number = 0;
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  for (std::string_view t : split_whitespace(s)) w.emplace_back(t);
  return w;
}

class Parser {
 public:
  Parser(std::string path, const SpeciesTable& species, std::string atom_style)
      : path_(std::move(path)), species_(species), forced_style_(std::move(atom_style)) {}

  Frame read() {
    std::ifstream in(path_);
    if (!in)
      throw Error(fmt::format("cannot open LAMMPS data file '{}'", path_), path_,
                  "relative paths are taken from the input file's directory");
    std::string raw;
    std::size_t number = 0;
    while (std::getline(in, raw)) {
      ++number;
      if (number == 1) continue;  // the title line, free text
      const auto hash = raw.find('#');
      Line l{trim(raw.substr(0, hash)),
             hash == std::string::npos ? std::string() : trim(raw.substr(hash + 1)), number};
      lines_.push_back(std::move(l));
    }
    header();
    sections();
    return finish();
  }

 private:
  std::string where(std::size_t line) const { return fmt::format("{}:{}", path_, line); }
  [[noreturn]] void fail(std::size_t line, const std::string& what,
                         const std::string& hint = kFix) const {
    throw Error(what, where(line), hint);
  }
  double number(const std::string& s, std::size_t line, const char* what) const {
    double v = 0;
    if (!parse_double(s, v) || !std::isfinite(v))
      fail(line, fmt::format("'{}' is not a number ({})", s, what), "check the line");
    return v;
  }
  std::int64_t integer(const std::string& s, std::size_t line, const char* what) const {
    long long v = 0;
    if (!parse_int(s, v))
      fail(line, fmt::format("'{}' is not an integer ({})", s, what), "check the line");
    return v;
  }

  static bool is_section(const std::string& t) {
    static const char* names[] = {"Atoms", "Velocities", "Masses", "Ellipsoids", "Lines",
                                  "Triangles", "Bodies", "Bonds", "Angles", "Dihedrals",
                                  "Impropers"};
    for (const char* n : names)
      if (t == n) return true;
    return t.size() > 7 && t.compare(t.size() - 7, 7, " Coeffs") == 0;
  }

  void header() {
    for (; at_ < lines_.size(); ++at_) {
      const Line& l = lines_[at_];
      if (l.text.empty()) continue;
      if (is_section(l.text)) break;
      const std::vector<std::string> w = words(l.text);
      const auto ends = [&](std::initializer_list<const char*> tail) {
        if (w.size() < tail.size()) return false;
        std::size_t k = w.size() - tail.size();
        for (const char* t : tail)
          if (w[k++] != t) return false;
        return true;
      };
      if (ends({"atoms"}) && w.size() == 2) {
        n_atoms_ = integer(w[0], l.number, "atoms");
        if (n_atoms_ < 0 || n_atoms_ > (std::int64_t{1} << 31))
          fail(l.number, fmt::format("{} atoms is beyond what a start file can hold", n_atoms_),
               "mesopart tags are 32-bit: at most 2^31 particles");
        atoms_line_ = l.number;
      } else if (ends({"atom", "types"}) && w.size() == 3) {
        n_types_ = integer(w[0], l.number, "atom types");
        types_line_ = l.number;
      } else if (ends({"xlo", "xhi"}) || ends({"ylo", "yhi"}) || ends({"zlo", "zhi"})) {
        if (w.size() != 4) fail(l.number, "a box line holds two numbers and its two names");
        const int d = w[2][0] - 'x';
        lo_[d] = number(w[0], l.number, "box bound");
        hi_[d] = number(w[1], l.number, "box bound");
        if (!(hi_[d] > lo_[d])) fail(l.number, "the box's upper bound must exceed its lower one");
        box_given_[d] = true;
      } else if (ends({"xy", "xz", "yz"}) && w.size() == 6) {
        for (int k = 0; k < 3; ++k)
          if (number(w[static_cast<std::size_t>(k)], l.number, "tilt") != 0.0)
            fail(l.number, "a triclinic (tilted) box", "mesopart boxes are orthorhombic");
      } else if (w.size() == 2 && (w[1] == "bonds" || w[1] == "angles" || w[1] == "dihedrals" ||
                                   w[1] == "impropers")) {
        if (integer(w[0], l.number, w[1].c_str()) != 0)
          fail(l.number, fmt::format("the file has {} {}: molecular topology", w[0], w[1]),
               "mesopart has no bonds; rigid bodies are [[body]] tables");
      } else if (w.size() == 3 && w[2] == "types") {
        // bond/angle/... types: harmless without bonds
      } else if (w.size() == 2 && (w[1] == "ellipsoids" || w[1] == "lines" ||
                                   w[1] == "triangles" || w[1] == "bodies")) {
        if (integer(w[0], l.number, w[1].c_str()) != 0)
          fail(l.number, fmt::format("the file has {} {}", w[0], w[1]));
      } else {
        fail(l.number, fmt::format("unknown header line '{}'", l.text),
             "the header holds 'N atoms', 'N atom types', 'lo hi xlo xhi' and the like");
      }
    }
    if (atoms_line_ == 0) fail(1, "no 'N atoms' line in the header");
    for (int d = 0; d < 3; ++d)
      if (!box_given_[d])
        fail(1, fmt::format("no '{0}lo {0}hi' line in the header", static_cast<char>('x' + d)));
    if (n_types_ > species_.size())
      fail(types_line_,
           fmt::format("{} atom types, but the input defines {} [[species]]", n_types_,
                       species_.size()),
           "type t is the t-th [[species]] table: define one per type");
  }

  /// The N lines after a section header (blank lines skipped).
  std::vector<const Line*> body(std::size_t count, const Line& header_line) {
    std::vector<const Line*> out;
    ++at_;
    while (out.size() < count && at_ < lines_.size()) {
      const Line& l = lines_[at_++];
      if (l.text.empty()) continue;
      if (is_section(l.text))
        fail(l.number, fmt::format("section '{}' (line {}) ends after {} of its {} lines",
                                   header_line.text, header_line.number, out.size(), count),
             "the header's counts and the sections disagree");
      out.push_back(&l);
    }
    if (out.size() < count)
      fail(header_line.number,
           fmt::format("section '{}' ends at the end of the file after {} of its {} lines",
                       header_line.text, out.size(), count),
           "the file is truncated");
    return out;
  }

  void sections() {
    while (at_ < lines_.size()) {
      const Line& h = lines_[at_];
      if (h.text.empty()) {
        ++at_;
        continue;
      }
      if (!is_section(h.text)) fail(h.number, fmt::format("'{}' is no section header", h.text));
      if (h.text == "Atoms") {
        atoms(h);
      } else if (h.text == "Velocities") {
        velocities_ = body(static_cast<std::size_t>(n_atoms_), h);
        velocities_line_ = h.number;
      } else if (h.text == "Masses") {
        for (const Line* l : body(static_cast<std::size_t>(n_types_), h)) {
          const auto w = words(l->text);
          if (w.size() != 2) fail(l->number, "a Masses line is 'type mass'");
          masses_[integer(w[0], l->number, "type")] = number(w[1], l->number, "mass");
        }
      } else if (h.text.find("Coeffs") != std::string::npos) {
        // Force-field coefficients: the interactions are the input's [[pair]] tables.
        const std::size_t n = h.text.rfind("PairIJ", 0) == 0
                                  ? static_cast<std::size_t>(n_types_ * (n_types_ + 1) / 2)
                                  : static_cast<std::size_t>(n_types_);
        if (h.text.rfind("Pair", 0) != 0)
          fail(h.number, fmt::format("section '{}' belongs to molecular topology", h.text),
               "mesopart has no bonds");
        body(n, h);
      } else {
        fail(h.number, fmt::format("section '{}' is not supported", h.text));
      }
    }
    if (atoms_.empty() && n_atoms_ > 0) fail(atoms_line_, "no Atoms section");
  }

  void atoms(const Line& h) {
    const std::string hint = words(h.comment).empty() ? "" : words(h.comment)[0];
    if (!hint.empty() && !find_style(hint))
      fail(h.number, fmt::format("atom style '{}'", hint));
    atoms_ = body(static_cast<std::size_t>(n_atoms_), h);
    if (!forced_style_.empty()) {
      // [particles] atom_style: the user's word overrides the file's (a wrong hint, or none).
      style_ = find_style(forced_style_);
      return;
    }
    if (!hint.empty()) {
      style_ = find_style(hint);
      return;
    }
    if (atoms_.empty()) return;
    // ASE writes no style hint for atomic, MDAnalysis none at all: the column count tells
    // atomic (5, 8) and sphere (7, 10, what write_data hints anyway); 6 and 9 columns are
    // charge or molecular, and 7 and 10 are full too, which only the user can tell apart.
    const std::size_t n = words(atoms_[0]->text).size();
    if (n == 5 || n == 8) {
      style_ = find_style("atomic");
    } else if (n == 7 || n == 10) {
      style_ = find_style("sphere");
    } else {
      fail(atoms_[0]->number,
           fmt::format("{} columns and no '# style' after Atoms: atomic has 5 or 8, charge and "
                       "molecular 6 or 9, sphere and full 7 or 10",
                       n),
           "name the style: 'Atoms # molecular' in the file, or [particles] atom_style = "
           "\"molecular\" (MDAnalysis writes molecular, or full when the atoms have charges)");
    }
  }

  Frame finish() {
    Frame f;
    Vec3 lo{lo_[0], lo_[1], lo_[2]}, hi{hi_[0], hi_[1], hi_[2]};
    f.box = Box(lo, hi, {true, true, true});
    f.where = path_;
    if (!style_) style_ = find_style("atomic");  // no atoms at all
    const bool sphere = style_->sphere;
    const std::size_t n = atoms_.size();
    f.id.resize(n);
    f.species.resize(n);
    f.x.resize(n);
    f.image.resize(n);
    f.has_id = f.has_image = true;
    f.has_mass = sphere || !masses_.empty();
    if (f.has_mass) f.mass.resize(n);
    if (sphere) {
      f.radius.resize(n);
      f.has_radius = true;
    }
    std::unordered_map<std::int64_t, std::size_t> index_of;
    const std::size_t base = style_->base;
    for (std::size_t i = 0; i < n; ++i) {
      const Line& l = *atoms_[i];
      const auto w = words(l.text);
      if (w.size() != base && w.size() != base + 3)
        fail(l.number, fmt::format("an Atoms line of style {} holds {} or {} values, this one {}",
                                   style_->name, base, base + 3, w.size()),
             w.size() == 7 || w.size() == 10 || w.size() == 6 || w.size() == 9
                 ? "name the style: 'Atoms # full' (or another) in the file, or [particles] "
                   "atom_style"
                 : kFix);
      const std::int64_t id = integer(w[0], l.number, "atom id");
      if (id < 1) fail(l.number, fmt::format("atom id {} (LAMMPS ids start at 1)", id));
      if (!index_of.emplace(id, i).second) fail(l.number, fmt::format("atom id {} twice", id));
      const std::int64_t type = integer(w[style_->type], l.number, "atom type");
      if (type < 1 || type > n_types_)
        fail(l.number, fmt::format("atom type {} outside 1..{}", type, n_types_));
      f.id[i] = id - 1;
      f.species[i] = species_[static_cast<int>(type - 1)].name;
      if (style_->charge >= 0 &&
          number(w[static_cast<std::size_t>(style_->charge)], l.number, "charge") != 0.0)
        fail(l.number, fmt::format("atom {} has charge {}: mesopart has no electrostatics",
                                   id, w[static_cast<std::size_t>(style_->charge)]),
             "set the charges to 0 in the file if they do not matter to this run");
      const std::size_t k = style_->x;
      if (sphere) {
        const double d = number(w[2], l.number, "diameter");
        const double rho = number(w[3], l.number, "density");
        if (d < 0 || rho <= 0) fail(l.number, "a sphere's diameter must be >= 0, its density > 0");
        f.radius[i] = d / 2;
        f.mass[i] = d > 0 ? rho * std::numbers::pi * d * d * d / 6 : rho;
      } else if (f.has_mass) {
        const auto m = masses_.find(type);
        if (m == masses_.end()) fail(l.number, fmt::format("no mass for type {} in Masses", type));
        f.mass[i] = m->second;
      }
      f.x[i] = {number(w[k], l.number, "x"), number(w[k + 1], l.number, "y"),
                number(w[k + 2], l.number, "z")};
      if (w.size() == base + 3)
        for (int d = 0; d < 3; ++d)
          f.image[i][d] = static_cast<std::int32_t>(
              integer(w[k + 3 + static_cast<std::size_t>(d)], l.number, "image flag"));
    }
    if (!velocities_.empty()) {
      f.v.assign(n, Vec3{});
      f.has_velocity = true;
      if (sphere) {
        f.omega.assign(n, Vec3{});
        f.has_omega = true;
      }
      std::vector<bool> seen(n, false);
      for (const Line* l : velocities_) {
        const auto w = words(l->text);
        const std::size_t want = sphere ? 7 : 4;
        if (w.size() != want)
          fail(l->number, fmt::format("a Velocities line of style {} holds {} values, this one {}",
                                      style_->name, want, w.size()));
        const auto at = index_of.find(integer(w[0], l->number, "atom id"));
        if (at == index_of.end() || seen[at->second])
          fail(l->number, fmt::format("velocity of atom {}, which the Atoms section does not "
                                      "hold (or holds a second velocity of)",
                                      w[0]));
        seen[at->second] = true;
        f.v[at->second] = {number(w[1], l->number, "vx"), number(w[2], l->number, "vy"),
                           number(w[3], l->number, "vz")};
        if (sphere)
          f.omega[at->second] = {number(w[4], l->number, "wx"), number(w[5], l->number, "wy"),
                                 number(w[6], l->number, "wz")};
      }
    }
    return f;
  }

  std::string path_;
  const SpeciesTable& species_;
  std::vector<Line> lines_;
  std::size_t at_ = 0;
  std::int64_t n_atoms_ = 0, n_types_ = 1;
  std::size_t atoms_line_ = 0, types_line_ = 1, velocities_line_ = 0;
  double lo_[3] = {}, hi_[3] = {};
  bool box_given_[3] = {};
  std::map<std::int64_t, double> masses_;
  std::string forced_style_;
  const AtomStyle* style_ = nullptr;
  std::vector<const Line*> atoms_, velocities_;
};

}  // namespace

bool is_lammps_atom_style(const std::string& name) { return find_style(name) != nullptr; }

Frame read_lammps_data(const std::string& path, const SpeciesTable& species,
                       const std::string& atom_style) {
  if (!atom_style.empty() && !find_style(atom_style))
    throw Error(fmt::format("atom_style '{}' is not one mesopart reads", atom_style), path, kFix);
  return Parser(path, species, atom_style).read();
}

}  // namespace mesopart
