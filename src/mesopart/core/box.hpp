// Box: an orthorhombic simulation cell [lo, hi); each axis periodic or bounded. Lengths may
// change during a run (barostat, compaction), so nothing else caches them.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

#include "mesopart/core/vec3.hpp"

namespace mesopart {

using Image = std::array<std::int32_t, 3>;

class Box {
 public:
  Box() = default;
  Box(Vec3 lo, Vec3 hi, std::array<bool, 3> periodic = {true, true, true});
  /// A periodic cube [0, L)^3.
  static Box cube(double length) { return Box({0, 0, 0}, {length, length, length}); }

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  Vec3 lengths() const { return hi_ - lo_; }
  double length(int d) const { return hi_[d] - lo_[d]; }
  double volume() const { const Vec3 l = lengths(); return l.x * l.y * l.z; }
  bool periodic(int d) const { return periodic_[d]; }
  const std::array<bool, 3>& periodic() const { return periodic_; }

  /// Changes the lengths keeping the centre fixed (what a barostat needs).
  void set_lengths(const Vec3& lengths);
  /// Sets new bounds directly (a moving wall changes one face only).
  void set_bounds(const Vec3& lo, const Vec3& hi);

  /// Minimum-image displacement on periodic axes; plain difference on bounded ones.
  Vec3 min_image(Vec3 d) const {
    for (int k = 0; k < 3; ++k)
      if (periodic_[k]) {
        const double l = hi_[k] - lo_[k];
        d[k] -= l * std::nearbyint(d[k] / l);
      }
    return d;
  }
  /// Folds x into [lo, hi) on periodic axes and counts the crossings in `image`.
  void wrap(Vec3& x, Image& image) const {
    for (int k = 0; k < 3; ++k) {
      if (!periodic_[k]) continue;
      const double l = hi_[k] - lo_[k];
      if (x[k] >= lo_[k] && x[k] < hi_[k]) continue;
      const double n = std::floor((x[k] - lo_[k]) / l);
      x[k] -= n * l;
      image[k] += static_cast<std::int32_t>(n);
      // Round-off can leave x == hi after the subtraction; fold that one last time.
      if (x[k] >= hi_[k]) { x[k] -= l; image[k] += 1; }
      if (x[k] < lo_[k]) { x[k] = lo_[k]; }
    }
  }
  /// The unwrapped position: x plus image * L.
  Vec3 unwrap(const Vec3& x, const Image& image) const {
    Vec3 u = x;
    for (int k = 0; k < 3; ++k) u[k] += image[k] * (hi_[k] - lo_[k]);
    return u;
  }
  bool contains(const Vec3& x) const {
    for (int k = 0; k < 3; ++k)
      if (x[k] < lo_[k] || x[k] >= hi_[k]) return false;
    return true;
  }

 private:
  Vec3 lo_{0, 0, 0}, hi_{1, 1, 1};
  std::array<bool, 3> periodic_{true, true, true};
};

}  // namespace mesopart
