#include "mesopart/io/dlpoly_config.hpp"

#include <cmath>
#include <fstream>
#include <unordered_set>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/text_fields.hpp"

namespace mesopart {

namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)), in_(path_) {
    if (!in_)
      throw Error(fmt::format("cannot open DL_POLY CONFIG file '{}'", path_), path_,
                  "relative paths are taken from the input file's directory");
  }
  /// The next line's words; false at the end of the file.
  bool next(std::vector<std::string>& w) {
    std::string line;
    if (!std::getline(in_, line)) return false;
    ++line_;
    w.clear();
    for (std::string_view t : split_whitespace(line)) w.emplace_back(t);
    return true;
  }
  std::vector<std::string> need(const char* what) {
    std::vector<std::string> w;
    if (!next(w))
      fail(fmt::format("the file ends where {} should be (line {})", what, line_ + 1),
           "the file is truncated, or levcfg or the atom count is wrong");
    return w;
  }
  [[noreturn]] void fail(const std::string& what,
                         const std::string& hint = "see DL_POLY's manual, 'The CONFIG File'") {
    throw Error(what, fmt::format("{}:{}", path_, line_), hint);
  }
  double number(const std::string& s, const char* what) {
    double v = 0;
    if (!parse_double(s, v) || !std::isfinite(v))
      fail(fmt::format("'{}' is not a number ({})", s, what));
    return v;
  }
  long long integer(const std::string& s, const char* what) {
    long long v = 0;
    if (!parse_int(s, v)) fail(fmt::format("'{}' is not an integer ({})", s, what));
    return v;
  }
  Vec3 vec(const char* what) {
    const auto w = need(what);
    if (w.size() < 3) fail(fmt::format("{} needs three numbers, the line has {}", what, w.size()));
    return {number(w[0], what), number(w[1], what), number(w[2], what)};
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
};

}  // namespace

Frame read_dlpoly_config(const std::string& path, bool& has_cell) {
  Reader r(path);
  r.need("the title line");
  const auto head = r.need("'levcfg imcon'");
  if (head.size() < 2) r.fail("the second line holds levcfg and imcon (and optionally the atom count)");
  const long long levcfg = r.integer(head[0], "levcfg");
  const long long imcon = r.integer(head[1], "imcon");
  if (levcfg < 0 || levcfg > 2) r.fail(fmt::format("levcfg = {}: it is 0, 1 or 2", levcfg));
  if (imcon < 0 || (imcon > 3 && imcon != 6))
    r.fail(fmt::format("imcon = {}: mesopart reads 0 (no cell), 1 (cubic), 2 (orthorhombic), "
                       "3 (parallelepiped, when it is orthorhombic) and 6 (x-y periodic slab)",
                       imcon),
           "mesopart boxes are orthorhombic and periodic or bounded per axis");
  const long long expected = head.size() >= 3 ? r.integer(head[2], "atom count") : -1;
  if (expected > (1LL << 31)) r.fail(fmt::format("{} atoms is beyond what a start file can hold", expected));
  Frame f;
  f.where = path;
  has_cell = imcon > 0;
  if (has_cell) {
    double L[3];
    for (int d = 0; d < 3; ++d) {
      const Vec3 a = r.vec("a cell vector");
      const double c[3] = {a.x, a.y, a.z};
      for (int k = 0; k < 3; ++k)
        if (k != d && c[k] != 0.0)
          r.fail("the cell is not orthorhombic (an off-diagonal component is not 0)",
                 "mesopart boxes are orthorhombic");
      L[d] = c[d];
      if (!(L[d] > 0)) r.fail("a cell vector's length must be > 0");
    }
    f.box = Box({-L[0] / 2, -L[1] / 2, -L[2] / 2}, {L[0] / 2, L[1] / 2, L[2] / 2},
                {true, true, imcon != 6});
  }
  std::vector<std::string> w;
  std::unordered_set<std::int64_t> seen;
  bool indexed = true;
  while (r.next(w)) {
    if (w.empty()) continue;
    const std::size_t k = f.x.size();
    f.species.push_back(w[0]);
    std::int64_t tag = static_cast<std::int64_t>(k);
    if (w.size() >= 2 && indexed) {
      const long long index = r.integer(w[1], "atom index");
      if (index < 1) r.fail(fmt::format("atom index {} (DL_POLY indices start at 1)", index));
      tag = index - 1;
    } else {
      indexed = false;
    }
    if (!seen.insert(tag).second) r.fail(fmt::format("atom index {} twice", tag + 1));
    f.id.push_back(tag);
    f.x.push_back(r.vec("a position"));
    if (levcfg >= 1) f.v.push_back(r.vec("a velocity (levcfg >= 1)"));
    if (levcfg >= 2) r.vec("a force (levcfg 2)");  // forces are recomputed
  }
  if (expected >= 0 && static_cast<long long>(f.x.size()) != expected)
    r.fail(fmt::format("the header says {} atoms, the file holds {}", expected, f.x.size()),
           "the file is truncated, or the header's count is wrong");
  if (f.x.empty()) r.fail("the file holds no atoms");
  f.has_id = true;
  f.has_velocity = levcfg >= 1;
  return f;
}

}  // namespace mesopart
