#include "mesopart/fibres/fibres_from_bodies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mesopart/core/error.hpp"
#include "mesopart/core/quaternion.hpp"

namespace mesopart {

namespace {

// Members written from com + rotate(q, offset) are on the axis to round-off; anything further
// off than this (relative to the body's length) is not a rod.
constexpr double kOffAxis = 1e-6;

std::string type_name(const BodyData& b, std::size_t body) {
  return b.type_names[static_cast<std::size_t>(b.type[body])];
}

}  // namespace

FibreSet fibres_from_bodies(const System& system, const std::vector<std::size_t>& bodies,
                            const std::string& where) {
  const BodyData& b = system.bodies;
  if (bodies.empty()) throw Error("no fibres: no rigid bodies are selected", where,
                                  "fibre analyses need rods: [[body]] shape = \"rod\"");
  FibreSet f;
  f.box = system.box;
  // The geometry is that of the body type; checked once per type.
  std::map<int, std::pair<double, double>> length_diameter;
  for (const std::size_t body : bodies) {
    const int type = b.type[body];
    auto it = length_diameter.find(type);
    if (it == length_diameter.end()) {
      const double l = b.type_length[static_cast<std::size_t>(type)];
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (std::uint32_t m = b.member_start[body]; m < b.member_start[body + 1]; ++m) {
        const Vec3& o = b.member_offset[m];
        if (std::hypot(o.x, o.y) > kOffAxis * l)
          throw Error(fmt::format("body type '{}' is not a rod: a sphere sits {:.3g} off its z "
                                  "axis",
                                  type_name(b, body), std::hypot(o.x, o.y)),
                      where, "fibre analyses take rods of fused spheres (shape = \"rod\")");
        lo = std::min(lo, o.z);
        hi = std::max(hi, o.z);
      }
      if (std::abs(lo + hi) > kOffAxis * l)
        throw Error(fmt::format("body type '{}' is not a symmetric rod (its spheres span z = "
                                "[{:.6g}, {:.6g}] about the centre of mass)",
                                type_name(b, body), lo, hi),
                    where, "fibre analyses take rods of identical fused spheres");
      const double d = l - (hi - lo);
      if (!(d > 0))
        throw Error(fmt::format("body type '{}' has length {:.6g} but its sphere centres span "
                                "{:.6g}: no room for a diameter",
                                type_name(b, body), l, hi - lo),
                    where);
      it = length_diameter.emplace(type, std::make_pair(l, d)).first;
    }
    f.add(b.com[body], rotate(b.orientation[body], Vec3{0, 0, 1}), it->second.first,
          it->second.second);
  }
  return f;
}

FibreSet fibres_from_frame(const Frame& frame, const std::string& where) {
  if (!frame.has_body)
    throw Error("the trajectory has no body column: it holds no rigid bodies", where,
                "write it with mesopart's extxyz writer from a run with [[body]] rods");
  if (!frame.has_radius)
    throw Error("the trajectory has no radius column: the fibre diameter is unknown", where);
  std::map<std::int64_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < frame.body.size(); ++i)
    if (frame.body[i] >= 0) members[frame.body[i]].push_back(i);
  if (members.empty())
    throw Error("no fibres: every sphere of the frame is a free particle (body = -1)", where);
  FibreSet f;
  f.box = frame.box;
  std::vector<Vec3> x;
  for (const auto& [body, list] : members) {
    // Unwrap by the minimum image to the first sphere (a body is shorter than half the box).
    x.clear();
    double d = 0.0;
    for (const std::size_t i : list) {
      x.push_back(frame.x[list.front()] + frame.box.min_image(frame.x[i] - frame.x[list.front()]));
      d = std::max(d, 2.0 * frame.radius[i]);
    }
    // The axis joins the two spheres furthest apart (rods: the end beads).
    std::size_t a = 0, c = 0;
    double far = 0.0;
    for (std::size_t p = 0; p < x.size(); ++p)
      for (std::size_t q = p + 1; q < x.size(); ++q)
        if (const double r2 = norm2(x[q] - x[p]); r2 > far) { far = r2; a = p; c = q; }
    const Vec3 u = far > 0 ? (x[c] - x[a]) / std::sqrt(far) : Vec3{0, 0, 1};
    const double span = std::sqrt(far);
    for (const Vec3& xi : x) {
      const Vec3 r = xi - x[a];
      const double off = norm(r - dot(r, u) * u);
      if (off > kOffAxis * (span + d))
        throw Error(fmt::format("body {} is not a rod: a sphere sits {:.3g} off the line of its "
                                "end spheres",
                                body, off),
                    where, "fibre analyses take rods of fused spheres (shape = \"rod\")");
    }
    f.add(0.5 * (x[a] + x[c]), u, span + d, d);
  }
  return f;
}

}  // namespace mesopart
