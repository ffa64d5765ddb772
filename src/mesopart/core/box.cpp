#include "mesopart/core/box.hpp"

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

Box::Box(Vec3 lo, Vec3 hi, std::array<bool, 3> periodic) : periodic_(periodic) {
  set_bounds(lo, hi);
}

void Box::set_bounds(const Vec3& lo, const Vec3& hi) {
  for (int d = 0; d < 3; ++d)
    if (!(hi[d] > lo[d]) || !std::isfinite(hi[d] - lo[d]))
      throw Error(fmt::format("box axis {} has lo = {} and hi = {}: hi must exceed lo", "xyz"[d],
                              lo[d], hi[d]),
                  "box");
  lo_ = lo;
  hi_ = hi;
}

void Box::set_lengths(const Vec3& lengths) {
  const Vec3 centre = 0.5 * (lo_ + hi_);
  set_bounds(centre - 0.5 * lengths, centre + 0.5 * lengths);
}

}  // namespace mesopart
