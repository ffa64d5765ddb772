#include "mesopart/analysis/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr double kPi = std::numbers::pi;

// Volume of the ball of radius r above a plane at height r - h (0 <= h <= 2r).
double cap_volume(double r, double h) {
  return kPi * h * h * (3.0 * r - h) / 3.0;
}

// Volume of the ball (radius r, centre 0) between the planes z0 <= z1, both in [-r, r]. Caps are
// differenced on the side away from the centre, so a thin slab near a pole keeps its digits.
double slab_volume(double r, double z0, double z1) {
  if (z0 >= 0.0) return cap_volume(r, r - z0) - cap_volume(r, r - z1);
  if (z1 <= 0.0) return cap_volume(r, r + z1) - cap_volume(r, r + z0);
  // z0 < 0 < z1: the bracket is at least 2 r^2 / 3, no cancellation.
  return kPi * (z1 - z0) * (r * r - (z1 * z1 + z1 * z0 + z0 * z0) / 3.0);
}

// sqrt(rho^2 - x^2) for |x| <= rho, factored for accuracy near |x| = rho.
double half_chord(double rho, double x) {
  return std::sqrt(std::max(0.0, (rho - x) * (rho + x)));
}

// Integral of sqrt(rho^2 - x^2) over [u, v], -rho <= u <= v <= rho. The angle
// asin(v/rho) - asin(u/rho) is taken by atan2 of its sine and cosine, which stays accurate for
// short pieces where the difference of two asin would cancel.
double chord_integral(double rho, double u, double v) {
  const double su = half_chord(rho, u), sv = half_chord(rho, v);
  const double angle = std::atan2(v * su - u * sv, su * sv + u * v);
  return 0.5 * (v * sv - u * su) + 0.5 * rho * rho * angle;
}

// Sorts a[0..n) ascending. The arrays hold at most 20 cut points; a plain insertion sort also
// avoids GCC 12's false -Warray-bounds on std::sort over a short std::array.
template <std::size_t N>
void sort_prefix(std::array<double, N>& a, int n) {
  for (int i = 1; i < n; ++i) {
    const double v = a[static_cast<std::size_t>(i)];
    int j = i - 1;
    for (; j >= 0 && a[static_cast<std::size_t>(j)] > v; --j)
      a[static_cast<std::size_t>(j) + 1] = a[static_cast<std::size_t>(j)];
    a[static_cast<std::size_t>(j + 1)] = v;
  }
}

// Exact area of the disc of radius rho centred at the origin inside [x0, x1] x [y0, y1]: the
// integral over x of the chord [-s(x), s(x)] clipped to [y0, y1], split where s(x) = |y0|, |y1|
// so that on each piece the clipped length is one of (y1 - y0), s - y0, y1 + s, 2 s.
double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (!(rho > 0.0)) return 0.0;
  x0 = std::max(x0, -rho);
  x1 = std::min(x1, rho);
  // A rectangle edge at or beyond the circle leaves that side of every chord on the circle;
  // decided here, since s(x) = rho at x = 0 would make the midpoint test below ambiguous.
  const bool top_beyond = y1 >= rho, bottom_beyond = y0 <= -rho;
  y0 = std::max(y0, -rho);
  y1 = std::min(y1, rho);
  if (x0 >= x1 || y0 >= y1) return 0.0;
  std::array<double, 6> cuts{};
  int n = 0;
  cuts[n++] = x0;
  for (const double y : {y0, y1}) {
    if (std::abs(y) >= rho) continue;
    const double w = half_chord(rho, y);
    if (w > x0 && w < x1) cuts[n++] = w;
    if (-w > x0 && -w < x1) cuts[n++] = -w;
  }
  cuts[n++] = x1;
  sort_prefix(cuts, n);
  double area = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const double u = cuts[k], v = cuts[k + 1];
    if (!(v > u)) continue;
    const double m = 0.5 * (u + v);
    const double s = half_chord(rho, m);
    if (std::min(y1, s) <= std::max(y0, -s)) continue;  // the chord misses [y0, y1] here
    const bool top_on_circle = top_beyond || s < y1;
    const bool bottom_on_circle = bottom_beyond || -s > y0;
    const double width = v - u;
    if (top_on_circle && bottom_on_circle) {
      area += 2.0 * chord_integral(rho, u, v);
    } else if (top_on_circle) {
      area += chord_integral(rho, u, v) - y0 * width;
    } else if (bottom_on_circle) {
      area += y1 * width + chord_integral(rho, u, v);
    } else {
      area += (y1 - y0) * width;
    }
  }
  return area;
}

// 7-point Gauss / 15-point Kronrod nodes and weights on [-1, 1] (QUADPACK qk15). Nodes are
// listed from the outermost inwards; odd indices are the Gauss nodes.
constexpr std::array<double, 8> kKronrodNodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr std::array<double, 8> kKronrodWeights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kGaussWeights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// Stop when the summed Kronrod-Gauss difference is below kRelativeTolerance of the result or
// kAbsoluteTolerance * r^3 (round-off in the area is ~1e-16 r^3 per interval, so a sliver of
// 1e-10 r^3 could never reach the relative target); kMaxIntervals bounds the cost regardless.
constexpr double kRelativeTolerance = 1e-13;
constexpr double kAbsoluteTolerance = 1e-14;
constexpr int kMaxIntervals = 200;

struct QuadInterval {
  int piece;
  double u0, u1;
  double value, error;
};

// V = integral over z of the disc-rectangle area, for the ball of radius r at the origin and the
// box [b0, b1] already clipped to [-r, r]^3 and non-empty.
double sphere_box_quadrature(double r, const Vec3& b0, const Vec3& b1) {
  const double x0 = b0.x, x1 = b1.x, y0 = b0.y, y1 = b1.y;
  const double z0 = b0.z, z1 = b1.z;
  // Kinks of the area as a function of z: where the circle of radius sqrt(r^2 - z^2) is tangent
  // to an edge line (rho = |d|) or passes a corner (rho^2 = x^2 + y^2).
  std::array<double, 20> cuts{};
  int n = 0;
  cuts[n++] = z0;
  auto add_kink = [&](double rho2) {
    const double q = r * r - rho2;
    if (!(q > 0.0)) return;
    const double z = std::sqrt(q);
    if (z > z0 && z < z1) cuts[n++] = z;
    if (-z > z0 && -z < z1) cuts[n++] = -z;
  };
  for (const double d : {x0, x1, y0, y1}) add_kink(d * d);
  for (const double x : {x0, x1})
    for (const double y : {y0, y1}) add_kink(x * x + y * y);
  cuts[n++] = z1;
  sort_prefix(cuts, n);
  n = static_cast<int>(std::unique(cuts.begin(), cuts.begin() + n) - cuts.begin());

  // Piece k is [cuts[k], cuts[k+1]], mapped from u in [0, 1] by z = a + L u^2 (3 - 2u).
  auto integrand = [&](int piece, double u) {
    const double a = cuts[piece], length = cuts[piece + 1] - cuts[piece];
    const double z = a + length * u * u * (3.0 - 2.0 * u);
    const double rho = std::sqrt(std::max(0.0, (r - z) * (r + z)));
    return disc_rectangle_area(rho, x0, x1, y0, y1) * 6.0 * length * u * (1.0 - u);
  };
  auto evaluate = [&](QuadInterval& iv) {
    const double centre = 0.5 * (iv.u0 + iv.u1), half = 0.5 * (iv.u1 - iv.u0);
    double kronrod = kKronrodWeights[7] * integrand(iv.piece, centre);
    double gauss = kGaussWeights[3] * integrand(iv.piece, centre);
    for (int k = 0; k < 7; ++k) {
      const double dx = half * kKronrodNodes[k];
      const double f = integrand(iv.piece, centre - dx) + integrand(iv.piece, centre + dx);
      kronrod += kKronrodWeights[k] * f;
      if (k % 2 == 1) gauss += kGaussWeights[k / 2] * f;
    }
    iv.value = kronrod * half;
    iv.error = std::abs(kronrod - gauss) * half;
  };

  const double absolute_tolerance = kAbsoluteTolerance * r * r * r;
  std::vector<QuadInterval> intervals;
  intervals.reserve(kMaxIntervals + 1);
  for (int k = 0; k + 1 < n; ++k) {
    intervals.push_back({k, 0.0, 1.0, 0.0, 0.0});
    evaluate(intervals.back());
  }
  // Globally adaptive: bisect the interval with the largest error estimate until the summed
  // estimate is below the tolerance (or the interval budget is spent: round-off noise).
  while (static_cast<int>(intervals.size()) < kMaxIntervals) {
    double total = 0.0, error = 0.0;
    std::size_t worst = 0;
    for (std::size_t k = 0; k < intervals.size(); ++k) {
      total += intervals[k].value;
      error += intervals[k].error;
      if (intervals[k].error > intervals[worst].error) worst = k;
    }
    if (!(error > std::max(kRelativeTolerance * std::abs(total), absolute_tolerance))) break;
    QuadInterval right = intervals[worst];
    const double middle = 0.5 * (right.u0 + right.u1);
    intervals[worst].u1 = middle;
    right.u0 = middle;
    evaluate(intervals[worst]);
    evaluate(right);
    intervals.push_back(right);
  }
  double total = 0.0;
  for (const auto& iv : intervals) total += iv.value;
  return total;
}

void check_region(const Vec3& lo, const Vec3& hi) {
  for (int d = 0; d < 3; ++d)
    if (!(hi[d] > lo[d]) || !std::isfinite(lo[d]) || !std::isfinite(hi[d]))
      throw Error(fmt::format("the packing region [({}, {}, {}), ({}, {}, {})] is empty or not "
                              "finite along axis {}",
                              lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, d),
                  "packing", "give region lo < hi on every axis");
}

std::pair<Vec3, Vec3> region_of(const Box& box, const PackingOptions& opt) {
  const auto region = opt.region ? *opt.region : std::pair<Vec3, Vec3>{box.lo(), box.hi()};
  check_region(region.first, region.second);
  return region;
}

// Checks every local particle once, serially (nothing may throw inside a parallel sum), and
// says which ones count.
std::vector<char> counted_particles(const ParticleData& p, const PackingOptions& opt) {
  const std::size_t n = p.n_local();
  std::vector<char> counted(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int s = p.species[i];
    if (!opt.count_species.empty() &&
        (s < 0 || static_cast<std::size_t>(s) >= opt.count_species.size()))
      throw Error(fmt::format("particle tag {} has species {}, but count_species has {} entries",
                              p.tag[i], s, opt.count_species.size()),
                  "packing", "give count_species one entry per species (or leave it empty)");
    const double r = p.radius[i];
    if (!(r >= 0.0) || !std::isfinite(r))
      throw Error(fmt::format("particle tag {} has radius {}", p.tag[i], r), "packing",
                  "radii must be finite and non-negative");
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(p.x[i][d]))
        throw Error(fmt::format("particle tag {} has a position that is not finite", p.tag[i]),
                    "packing");
    counted[i] = opt.count_species.empty() || opt.count_species[static_cast<std::size_t>(s)];
  }
  return counted;
}

// Calls visit(image_centre) for each periodic image of a sphere at x (radius r) that can reach
// [lo, hi]; on bounded axes only the particle itself.
template <class F>
void for_each_image(const Box& box, const Vec3& x, double r, const Vec3& lo, const Vec3& hi,
                    F&& visit) {
  std::array<long long, 3> first{0, 0, 0}, last{0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    if (!box.periodic(d)) continue;
    const double length = box.length(d);
    first[d] = static_cast<long long>(std::ceil((lo[d] - r - x[d]) / length));
    last[d] = static_cast<long long>(std::floor((hi[d] + r - x[d]) / length));
  }
  for (long long kz = first[2]; kz <= last[2]; ++kz)
    for (long long ky = first[1]; ky <= last[1]; ++ky)
      for (long long kx = first[0]; kx <= last[0]; ++kx)
        visit(Vec3{x.x + static_cast<double>(kx) * box.length(0),
                   x.y + static_cast<double>(ky) * box.length(1),
                   x.z + static_cast<double>(kz) * box.length(2)});
}

double region_volume(const Vec3& lo, const Vec3& hi) {
  return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
}

}  // namespace

double sphere_box_volume(const Vec3& centre, double radius, const Vec3& lo, const Vec3& hi) {
  if (!(radius >= 0.0))
    throw Error(fmt::format("sphere radius {} is negative or NaN", radius), "sphere_box_volume");
  if (radius == 0.0) return 0.0;
  // The box relative to the centre, clipped to the sphere's bounding cube (that changes nothing
  // in the intersection and keeps every cut within [-r, r]).
  Vec3 b0, b1;
  std::array<bool, 3> axis_inside{};
  double far_corner2 = 0.0, gap2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double l = lo[d] - centre[d], h = hi[d] - centre[d];
    if (!(h >= l))
      throw Error(fmt::format("box lo {} > hi {} along axis {}", lo[d], hi[d], d),
                  "sphere_box_volume");
    if (l >= radius || h <= -radius) return 0.0;
    const double far = std::max(std::abs(l), std::abs(h));
    far_corner2 += far * far;
    const double gap = l > 0.0 ? l : (h < 0.0 ? -h : 0.0);
    gap2 += gap * gap;
    b0[d] = std::max(l, -radius);
    b1[d] = std::min(h, radius);
    axis_inside[d] = l <= -radius && h >= radius;
  }
  const double r2 = radius * radius;
  if (gap2 >= r2) return 0.0;  // the nearest point of the box is outside the ball
  if (far_corner2 <= r2) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);  // box in ball
  const int inside_count = axis_inside[0] + axis_inside[1] + axis_inside[2];
  if (inside_count == 3) return 4.0 / 3.0 * kPi * radius * r2;
  if (inside_count == 2) {
    const int d = !axis_inside[0] ? 0 : (!axis_inside[1] ? 1 : 2);
    return slab_volume(radius, b0[d], b1[d]);
  }
  return sphere_box_quadrature(radius, b0, b1);
}

double packing_fraction(const ParticleData& p, const Box& box, const PackingOptions& opt) {
  // Plain references, not a structured binding: the lambdas below capture them, which clang
  // 14 (the sanitizer and fuzz build) does not allow for bindings.
  const std::pair<Vec3, Vec3> region = region_of(box, opt);
  const Vec3& lo = region.first;
  const Vec3& hi = region.second;
  const std::vector<char> counted = counted_particles(p, opt);
  const double solid = block_sum<double>(p.n_local(), [&](std::size_t i) {
    if (!counted[i]) return 0.0;
    double v = 0.0;
    const double r = p.radius[i];
    for_each_image(box, p.x[i], r, lo, hi,
                   [&](const Vec3& c) { v += sphere_box_volume(c, r, lo, hi); });
    return v;
  });
  return solid / region_volume(lo, hi);
}

std::vector<double> packing_profile(const ParticleData& p, const Box& box, int axis, int n_bins,
                                    const PackingOptions& opt) {
  if (axis < 0 || axis > 2)
    throw Error(fmt::format("profile axis {} is not 0, 1 or 2", axis), "packing profile");
  if (n_bins <= 0)
    throw Error(fmt::format("profile bins = {} must be positive", n_bins), "packing profile");
  // Plain references, not a structured binding: the lambdas below capture them, which clang
  // 14 (the sanitizer and fuzz build) does not allow for bindings.
  const std::pair<Vec3, Vec3> region = region_of(box, opt);
  const Vec3& lo = region.first;
  const Vec3& hi = region.second;
  const std::vector<char> counted = counted_particles(p, opt);
  const double width = (hi[axis] - lo[axis]) / n_bins;
  auto bin_bounds = [&](int b) {
    Vec3 b_lo = lo, b_hi = hi;
    b_lo[axis] = lo[axis] + b * width;
    if (b + 1 < n_bins) b_hi[axis] = lo[axis] + (b + 1) * width;
    return std::pair<Vec3, Vec3>{b_lo, b_hi};
  };
  // Serial, in particle order: each bin's sum has a fixed order of terms.
  std::vector<double> solid(static_cast<std::size_t>(n_bins), 0.0);
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    if (!counted[i]) continue;
    const double r = p.radius[i];
    for_each_image(box, p.x[i], r, lo, hi, [&](const Vec3& c) {
      const double s_lo = (c[axis] - r - lo[axis]) / width, s_hi = (c[axis] + r - lo[axis]) / width;
      if (s_hi < 0.0 || s_lo >= n_bins) return;
      const int first = std::max(0, static_cast<int>(std::floor(s_lo)));
      const int last = std::min(n_bins - 1, static_cast<int>(std::floor(s_hi)));
      for (int b = first; b <= last; ++b) {
        const auto [b_lo, b_hi] = bin_bounds(b);
        solid[static_cast<std::size_t>(b)] += sphere_box_volume(c, r, b_lo, b_hi);
      }
    });
  }
  std::vector<double> fraction(solid.size());
  for (int b = 0; b < n_bins; ++b) {
    const auto [b_lo, b_hi] = bin_bounds(b);
    fraction[static_cast<std::size_t>(b)] =
        solid[static_cast<std::size_t>(b)] / region_volume(b_lo, b_hi);
  }
  return fraction;
}

}  // namespace mesopart
