#include "mesopart/fibres/fibre_generation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/segment_distance.hpp"

namespace mesopart {
namespace {

constexpr const char* kWhere = "fibre generation";
constexpr double kPi = std::numbers::pi;

bool finite_positive(double v) {
  return v > 0.0 && std::isfinite(v);
}

// The last word of the counter names what a draw is for, so the length, the axis and the
// centre attempts of fibre k are independent streams that no other fibre's draws can shift.
constexpr std::uint64_t kLengthDraw = 0, kAxisDraw = 1, kCentreDraw = 2;
constexpr std::uint64_t centre_draw(std::uint64_t attempt) {
  return kCentreDraw + 4 * attempt;
}

CounterRng fibre_rng(std::uint64_t seed, std::uint64_t realisation, std::uint64_t k,
                     std::uint64_t purpose) {
  return CounterRng(seed, StreamId::fibre_generation, realisation, k, purpose);
}

// ---------------------------------------------------------------------------------------------
// Maier-Saupe: with x = |u.n| and a = 3 kappa / 2, p(x) ~ exp(a x^2) on [0, 1] (the x-independent
// part of kappa P2 cancels), and <P2> = (3 <x^2> - 1) / 2.

/// Dawson's integral F(y) = exp(-y^2) int_0^y exp(t^2) dt for y >= 1. Below 7: Rybicki's sum
/// (Numerical Recipes 6.10) with h = 0.2, whose error ~exp(-(pi / 2h)^2) is below round-off,
/// over the terms within exp(-49) of the peak. From 7: the asymptotic series
/// (1 / 2y) sum_k (2k-1)!! / (2y^2)^k, summed to its smallest term (then ~exp(-y^2) < 1e-21).
double dawson(double y) {
  if (y >= 7.0) {
    const double q = 2.0 * y * y;
    double term = 1.0, sum = 1.0;
    for (int k = 1; k < 200; ++k) {
      const double next = term * (2.0 * k - 1.0) / q;
      if (next >= term) break;  // the series starts to diverge
      term = next;
      sum += term;
      if (term < 1e-18 * sum) break;
    }
    return sum / (2.0 * y);
  }
  constexpr double h = 0.2, half_width = 7.0;
  const auto first = static_cast<long>(std::ceil((y - half_width) / h));
  const auto last = static_cast<long>(std::floor((y + half_width) / h));
  double sum = 0.0;
  for (long n = first; n <= last; ++n) {
    if (n % 2 == 0) continue;
    const double dy = y - static_cast<double>(n) * h;
    sum += std::exp(-dy * dy) / static_cast<double>(n);
  }
  return sum / std::sqrt(kPi);
}

/// <x^2> for p(x) ~ exp(a x^2) on [0, 1].
double mean_x2(double a) {
  if (std::abs(a) <= 1.0) {
    // Power series of int x^{2j} exp(a x^2) dx = sum_n a^n / (n! (2n + 2j + 1)), j = 0, 1:
    // converges fast here, and the closed forms below would cancel (1/2a - 1/2a).
    double m0 = 0.0, m1 = 0.0, an = 1.0;
    for (int n = 0; n < 40; ++n) {
      m0 += an / (2.0 * n + 1.0);
      m1 += an / (2.0 * n + 3.0);
      an *= a / (n + 1.0);
      if (std::abs(an) < 1e-20) break;
    }
    return m1 / m0;
  }
  if (a > 0.0) {
    // <x^2> = e^a / (2 a Z) - 1 / (2a), Z = int_0^1 e^{a x^2} = e^a F(sqrt a) / sqrt a.
    const double y = std::sqrt(a);
    return 1.0 / (2.0 * y * dawson(y)) - 0.5 / a;
  }
  // a = -b < 0: Z = sqrt(pi) erf(sqrt b) / (2 sqrt b); exp(-b) underflows harmlessly.
  const double b = -a;
  return 0.5 / b - std::exp(-b) / (std::sqrt(kPi * b) * std::erf(std::sqrt(b)));
}

/// |u.n| from p(x) ~ exp(a x^2) on [0, 1], exactly, by rejection.
double sample_maier_saupe_x(double a, CounterRng& rng) {
  if (a == 0.0) return rng.uniform();
  if (a > 0.0) {
    // Envelope exp(a x) >= exp(a x^2) on [0, 1], drawn by its inverse CDF written so that
    // neither large nor tiny a overflows or cancels; acceptance exp(-a x (1 - x)), on average
    // between 1/2 (a -> inf) and 1 (a -> 0).
    const double m = -std::expm1(-a);  // 1 - e^{-a}
    for (;;) {
      const double x = std::clamp(1.0 + std::log1p(-(1.0 - rng.uniform()) * m) / a, 0.0, 1.0);
      if (std::log(rng.uniform()) <= -a * x * (1.0 - x)) return x;
    }
  }
  const double b = -a;
  if (b <= 1.0) {
    // Uniform proposals, acceptance exp(-b x^2) >= 1/e, on average >= 0.75.
    for (;;) {
      const double x = rng.uniform();
      if (std::log(rng.uniform()) <= -b * x * x) return x;
    }
  }
  // A half-normal of variance 1 / 2b cut at 1: accepted with probability erf(sqrt b) >= 0.84.
  const double sigma = std::sqrt(0.5 / b);
  for (;;) {
    const double x = std::abs(rng.normal()) * sigma;
    if (x <= 1.0) return x;
  }
}

/// An orthonormal frame (e1, e2) normal to the unit vector n.
std::array<Vec3, 2> normal_frame(const Vec3& n) {
  const Vec3 e = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z)
                     ? Vec3{1, 0, 0}
                     : (std::abs(n.y) <= std::abs(n.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  Vec3 e1 = cross(n, e);
  e1 /= norm(e1);
  return {e1, cross(n, e1)};
}

/// The unit vector at cos(theta) = c from n and a uniform azimuth.
Vec3 axis_at(const Vec3& n, double c, CounterRng& rng) {
  const auto [e1, e2] = normal_frame(n);
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double phi = 2.0 * kPi * rng.uniform();
  const Vec3 u = (s * std::cos(phi)) * e1 + (s * std::sin(phi)) * e2 + c * n;
  return u / norm(u);
}

Vec3 unit_director(const Vec3& director) {
  const double length = norm(director);
  if (!finite_positive(length))
    throw Error(
        fmt::format("director ({}, {}, {}) has no direction", director.x, director.y, director.z),
        kWhere, "give the director as a non-zero vector, e.g. [0, 0, 1]");
  return director / length;
}

// ---------------------------------------------------------------------------------------------
// Lognormal lengths: ln L normal with these parameters, so that L has the asked mean and sd.
struct LogNormal {
  double mu = 0.0, sigma = 0.0;
};
LogNormal lognormal_parameters(double mean, double sd) {
  const double s2 = std::log1p((sd / mean) * (sd / mean));
  return {std::log(mean) - 0.5 * s2, std::sqrt(s2)};
}
/// P(Z >= t) for a standard normal Z.
double upper_tail(double t) {
  return 0.5 * std::erfc(t / std::numbers::sqrt2);
}

// ---------------------------------------------------------------------------------------------
// The overlap search of the insertion: a uniform grid over the box with cells of at least
// L_max, each a linked list of the fibres placed in it. Two fibres can touch only when their
// centres are within (L_i + L_j) / 2 <= L_max, so a candidate needs the 27 cells around its own
// — counted on the unrolled periodic line, so that in a box of only one or two cells along an
// axis each periodic image of a cell is visited once with its own shift (a fibre can then touch
// two images of the same neighbour).
class FibreGrid {
 public:
  struct Placed {
    Vec3 centre;  ///< in the box on periodic axes
    Vec3 axis;
    double half_segment, radius;
  };

  /// `longest`: the longest L of the fibres that will be placed.
  FibreGrid(const Box& box, double longest, std::size_t capacity) : box_(box), longest_(longest) {
    // The margin keeps a cell at least L_max long after the division's round-off.
    const double min_cell = longest * (1.0 + 1e-9);
    for (int d = 0; d < 3; ++d)
      dims_[d] = static_cast<int>(std::clamp(std::floor(box.length(d) / min_cell), 1.0, 1.0e6));
    // Keep the cell count O(N): a few fibres in a huge box would otherwise make more cells
    // than fibres. Coarser cells stay correct (they only hold more fibres).
    const double budget = 2.0 * static_cast<double>(capacity) + 1000.0;
    const double total = static_cast<double>(dims_[0]) * dims_[1] * dims_[2];
    if (total > budget) {
      const double shrink = std::cbrt(total / budget);
      for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, static_cast<int>(dims_[d] / shrink));
    }
    for (int d = 0; d < 3; ++d) cell_length_[d] = box.length(d) / dims_[d];
    head_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], -1);
    placed_.reserve(capacity);
    next_.reserve(capacity);
  }

  void add(const Placed& p) {
    const std::size_t cell = index(coords(p.centre));
    placed_.push_back(p);
    next_.push_back(head_[cell]);
    head_[cell] = static_cast<std::int64_t>(placed_.size() - 1);
  }

  /// True when the candidate's surface gap to some placed fibre, through any image, is <= 0.
  bool overlaps(const Placed& c) {
    const double reach = 2.0 * c.half_segment + 2.0 * c.radius;  // its L
    const std::array<int, 3> own = coords(c.centre);
    // Per axis: the (cell, shift, slab gap) of the unrolled cells own - 1 .. own + 1.
    std::array<std::array<AxisCell, 3>, 3> cells{};
    std::array<int, 3> n_cells{};
    // Any placed fibre within (L + L_max) / 2 of the centre can touch; the cells are >= L_max.
    const double search = 0.5 * (reach + longest_) * (1.0 + 1e-9);
    for (int d = 0; d < 3; ++d) {
      const double rel = c.centre[d] - box_.lo()[d];
      const double h = cell_length_[d];
      for (int k = own[d] - 1; k <= own[d] + 1; ++k) {
        const double gap = k < own[d] ? rel - (k + 1) * h : (k > own[d] ? k * h - rel : 0.0);
        if (gap > search) continue;
        if (box_.periodic(d)) {
          const int wrap = k < 0 ? -1 : (k >= dims_[d] ? 1 : 0);
          cells[d][n_cells[d]++] = {k - wrap * dims_[d], wrap * box_.length(d), gap};
        } else if (k >= 0 && k < dims_[d]) {
          cells[d][n_cells[d]++] = {k, 0.0, gap};
        }
      }
    }
    const double search2 = search * search;
    for (int iz = 0; iz < n_cells[2]; ++iz)
      for (int iy = 0; iy < n_cells[1]; ++iy) {
        const AxisCell& cz = cells[2][iz];
        const AxisCell& cy = cells[1][iy];
        const double gap_yz = cz.gap * cz.gap + cy.gap * cy.gap;
        if (gap_yz > search2) continue;
        for (int ix = 0; ix < n_cells[0]; ++ix) {
          const AxisCell& cx = cells[0][ix];
          if (gap_yz + cx.gap * cx.gap > search2) continue;
          const Vec3 shift{cx.shift, cy.shift, cz.shift};
          for (std::int64_t j = head_[index({cx.index, cy.index, cz.index})]; j >= 0;
               j = next_[static_cast<std::size_t>(j)])
            if (touches(c, placed_[static_cast<std::size_t>(j)], shift)) return true;
        }
      }
    return false;
  }

 private:
  struct AxisCell {
    int index = 0;       ///< cell coordinate in the grid
    double shift = 0.0;  ///< periodic shift added to the centres stored there
    double gap = 0.0;    ///< distance from the candidate to that cell's slab along this axis
  };

  static bool touches(const Placed& c, const Placed& p, const Vec3& shift) {
    const Vec3 other = p.centre + shift;
    const double contact = c.radius + p.radius;
    const double reach = c.half_segment + p.half_segment + contact;
    if (norm2(c.centre - other) > reach * reach) return false;
    const SegmentClosest s =
        closest_points(c.centre, c.axis, c.half_segment, other, p.axis, p.half_segment);
    return s.distance2 <= contact * contact;  // gap <= 0
  }

  std::array<int, 3> coords(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) {
      const double k = std::floor((x[d] - box_.lo()[d]) / cell_length_[d]);
      c[d] = static_cast<int>(std::clamp(k, 0.0, static_cast<double>(dims_[d] - 1)));
    }
    return c;
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * static_cast<std::size_t>(dims_[1]) +
            static_cast<std::size_t>(c[1])) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>(c[0]);
  }

  const Box& box_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 cell_length_;
  double longest_;
  std::vector<std::int64_t> head_, next_;
  std::vector<Placed> placed_;
};

// ---------------------------------------------------------------------------------------------

/// The N fibres' lengths and axes, fibre k from its own counters.
struct Draws {
  std::vector<double> length;
  std::vector<Vec3> axis;
};

Draws draw_lengths_and_axes(const FibreRecipe& recipe, std::size_t n, std::uint64_t seed,
                            std::uint64_t realisation) {
  Draws out;
  out.length.resize(n);
  out.axis.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    CounterRng length_rng = fibre_rng(seed, realisation, k, kLengthDraw);
    out.length[k] = recipe.lengths.sample(length_rng, recipe.diameter);
    CounterRng axis_rng = fibre_rng(seed, realisation, k, kAxisDraw);
    out.axis[k] = recipe.orientations.sample(axis_rng);
  }
  return out;
}

/// Refuses a periodic axis not longer than the longest fibre drawn (it would meet itself).
void check_box_fits(const Box& box, double longest, const FibreRecipe& recipe) {
  for (int d = 0; d < 3; ++d)
    if (box.periodic(d) && !(box.length(d) > longest))
      throw Error(fmt::format("the box is {:.6g} long along {} but the longest fibre is "
                              "L = {:.6g}: a fibre would meet its own periodic image",
                              box.length(d), "xyz"[d], longest),
                  kWhere,
                  recipe.lengths.kind == LengthDistribution::Kind::lognormal
                      ? "make the box longer than the longest fibre (a lognormal has a long "
                        "tail: leave room for several standard deviations above the mean)"
                      : "make the box longer than the longest fibre, or shorten the fibres");
}

std::size_t requested_count(const Box& box, const FibreRecipe& recipe, const FibreAmount& amount,
                            const char* measure_name) {
  if (amount.kind == FibreAmount::Kind::volume_measure)
    return fibre_count_for_measure(box, recipe, amount.measure, measure_name);
  if (amount.count == 0)
    throw Error("zero fibres requested", kWhere,
                fmt::format("ask for at least one fibre (count), or give {} > 0", measure_name));
  if (static_cast<double>(amount.count) > max_generated_fibres)
    throw Error(fmt::format("{} fibres requested, more than the {:.0e} this generator makes",
                            amount.count, max_generated_fibres),
                kWhere, "ask for fewer fibres (count) or a smaller box");
  return amount.count;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

double maier_saupe_s2(double kappa) {
  if (std::isnan(kappa)) throw Error("Maier-Saupe kappa is NaN", kWhere);
  // Beyond 1e300 the limits are exact in double (1 - 1/kappa rounds to 1), and 1.5 kappa
  // could overflow.
  if (kappa > 1e300) return 1.0;
  if (kappa < -1e300) return -0.5;
  return 1.5 * mean_x2(1.5 * kappa) - 0.5;
}

double maier_saupe_kappa(double s2) {
  if (!(s2 > -0.5 && s2 < 1.0))
    throw Error(fmt::format("nematic order s2 = {} is outside (-0.5, 1)", s2), kWhere,
                "S2 = 1 is perfect alignment (use the aligned distribution), -0.5 all axes in the "
                "plane normal to the director; 0 is isotropic");
  if (s2 == 0.0) return 0.0;
  // <P2>(kappa) increases (its derivative is the variance of P2): bracket, then bisect.
  double lo = 0.0, hi = 0.0;
  if (s2 > 0.0) {
    hi = 1.0;
    while (maier_saupe_s2(hi) < s2) {
      lo = hi;
      hi *= 2.0;
    }
  } else {
    lo = -1.0;
    while (maier_saupe_s2(lo) > s2) {
      hi = lo;
      lo *= 2.0;
    }
  }
  for (int iteration = 0; iteration < 400; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (maier_saupe_s2(mid) < s2)
      lo = mid;
    else
      hi = mid;
    if (hi - lo <= 1e-14 * std::max(std::abs(lo), std::abs(hi))) break;
  }
  return 0.5 * (lo + hi);
}

double cone_s2(double theta_c) {
  if (!(theta_c > 0.0 && theta_c <= 0.5 * kPi))
    throw Error(fmt::format("cone half angle {} rad is outside (0, pi/2]", theta_c), kWhere,
                "give the cone's half angle in radians, above 0 and at most pi/2 (= isotropic); "
                "for all axes along the director use the aligned distribution");
  // <P2> of x = cos(theta) uniform on [c, 1]: (1/(1-c)) int_c^1 (3x^2 - 1)/2 dx = c (1 + c) / 2.
  const double c = std::cos(theta_c);
  return 0.5 * c * (1.0 + c);
}

double cone_angle_for_s2(double s2) {
  if (!(s2 >= 0.0 && s2 < 1.0))
    throw Error(fmt::format("a cone cannot have nematic order s2 = {}", s2), kWhere,
                "a cone distribution has S2 in [0, 1); for S2 < 0 use maier_saupe, for S2 = 1 "
                "the aligned distribution");
  return std::acos(0.5 * (std::sqrt(1.0 + 8.0 * s2) - 1.0));
}

OrientationDistribution OrientationDistribution::isotropic() {
  return {};
}

OrientationDistribution OrientationDistribution::aligned(const Vec3& director) {
  OrientationDistribution d;
  d.kind = Kind::aligned;
  d.director = unit_director(director);
  return d;
}

OrientationDistribution OrientationDistribution::cone(double theta_c, const Vec3& director) {
  OrientationDistribution d;
  d.kind = Kind::cone;
  d.director = unit_director(director);
  d.cone_angle = theta_c;
  d.validate();
  return d;
}

OrientationDistribution OrientationDistribution::cone_with_s2(double s2, const Vec3& director) {
  return cone(cone_angle_for_s2(s2), director);
}

OrientationDistribution OrientationDistribution::maier_saupe(double s2, const Vec3& director) {
  OrientationDistribution d;
  d.kind = Kind::maier_saupe;
  d.director = unit_director(director);
  d.kappa = maier_saupe_kappa(s2);
  return d;
}

void OrientationDistribution::validate() const {
  if (kind != Kind::isotropic) unit_director(director);
  if (kind == Kind::cone) cone_s2(cone_angle);  // throws outside (0, pi/2]
  if (kind == Kind::maier_saupe && !std::isfinite(kappa))
    throw Error(fmt::format("Maier-Saupe kappa = {} is not finite", kappa), kWhere,
                "build it with OrientationDistribution::maier_saupe(s2) and s2 in (-0.5, 1)");
}

double OrientationDistribution::s2() const {
  switch (kind) {
    case Kind::isotropic:
      return 0.0;
    case Kind::aligned:
      return 1.0;
    case Kind::cone:
      return cone_s2(cone_angle);
    case Kind::maier_saupe:
      return maier_saupe_s2(kappa);
  }
  return 0.0;
}

Vec3 OrientationDistribution::sample(CounterRng& rng) const {
  const Vec3 n = kind == Kind::isotropic ? Vec3{0.0, 0.0, 1.0} : unit_director(director);
  switch (kind) {
    case Kind::isotropic:
      return axis_at(n, 2.0 * rng.uniform() - 1.0, rng);
    case Kind::aligned:
      return n;
    case Kind::cone: {
      const double c = 1.0 - (1.0 - std::cos(cone_angle)) * rng.uniform();
      return axis_at(n, rng.uniform() < 0.5 ? c : -c, rng);
    }
    case Kind::maier_saupe: {
      const double x = sample_maier_saupe_x(1.5 * kappa, rng);
      return axis_at(n, rng.uniform() < 0.5 ? x : -x, rng);
    }
  }
  return n;
}

// ---------------------------------------------------------------------------------------------

LengthDistribution LengthDistribution::fixed(double length) {
  LengthDistribution d;
  d.kind = Kind::fixed;
  d.length = length;
  return d;
}

LengthDistribution LengthDistribution::uniform(double min, double max) {
  LengthDistribution d;
  d.kind = Kind::uniform;
  d.min = min;
  d.max = max;
  return d;
}

LengthDistribution LengthDistribution::lognormal(double mean, double sd) {
  LengthDistribution d;
  d.kind = Kind::lognormal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

void LengthDistribution::validate(double diameter) const {
  const std::string tip = "L is measured tip to tip, so L/D >= 1 (L = D is a sphere)";
  switch (kind) {
    case Kind::fixed:
      if (!(length >= diameter) || !std::isfinite(length))
        throw Error(fmt::format("fibre length L = {} is below the diameter D = {} "
                                "(L/D = {:.4g} < 1)",
                                length, diameter, length / diameter),
                    kWhere, tip);
      return;
    case Kind::uniform:
      if (!(min >= diameter) || !std::isfinite(min))
        throw Error(fmt::format("shortest fibre length length_min = {} is below the diameter "
                                "D = {} (L/D = {:.4g} < 1)",
                                min, diameter, min / diameter),
                    kWhere, tip);
      if (!(max >= min) || !std::isfinite(max))
        throw Error(fmt::format("longest fibre length length_max = {} is below "
                                "length_min = {}",
                                max, min),
                    kWhere, "give length_min <= length_max");
      return;
    case Kind::lognormal: {
      if (!finite_positive(mean))
        throw Error(fmt::format("mean fibre length length_mean = {} must be > 0", mean), kWhere);
      if (!(sd >= 0.0) || !std::isfinite(sd))
        throw Error(fmt::format("length standard deviation length_sd = {} must be >= 0", sd),
                    kWhere);
      const double median = mean / std::sqrt(1.0 + (sd / mean) * (sd / mean));
      if (!(median >= diameter))
        throw Error(fmt::format("the lognormal lengths (length_mean = {}, length_sd = {}) have "
                                "median {:.4g} below the diameter D = {}: more than half of the "
                                "draws would have L < D and be redrawn",
                                mean, sd, median, diameter),
                    kWhere,
                    "raise length_mean or lower length_sd (draws with L < D are redrawn, so "
                    "the distribution must lie mostly above D)");
      return;
    }
  }
}

double LengthDistribution::mean_length(double diameter) const {
  switch (kind) {
    case Kind::fixed:
      return length;
    case Kind::uniform:
      return 0.5 * (min + max);
    case Kind::lognormal: {
      if (sd == 0.0) return mean;
      // E[L | L >= D] = e^{mu + sigma^2/2} P(Z >= z0 - sigma) / P(Z >= z0), z0 = (ln D - mu)/sigma.
      const LogNormal p = lognormal_parameters(mean, sd);
      const double z0 = (std::log(diameter) - p.mu) / p.sigma;
      return mean * upper_tail(z0 - p.sigma) / upper_tail(z0);
    }
  }
  return length;
}

double LengthDistribution::mean_volume(double diameter) const {
  const double d = diameter;
  return kPi * d * d * (mean_length(d) - d) / 4.0 + kPi * d * d * d / 6.0;
}

double LengthDistribution::max_length() const {
  switch (kind) {
    case Kind::fixed:
      return length;
    case Kind::uniform:
      return max;
    case Kind::lognormal:
      return sd == 0.0 ? mean : std::numeric_limits<double>::infinity();
  }
  return length;
}

double LengthDistribution::sample(CounterRng& rng, double diameter) const {
  switch (kind) {
    case Kind::fixed:
      return length;
    case Kind::uniform:
      return min + (max - min) * rng.uniform();
    case Kind::lognormal: {
      if (sd == 0.0) return mean;
      const LogNormal p = lognormal_parameters(mean, sd);
      // Redraw below D (validate() keeps the median >= D, so each draw succeeds with p >= 1/2).
      for (;;) {
        const double l = std::exp(p.mu + p.sigma * rng.normal());
        if (l >= diameter) return l;
      }
    }
  }
  return length;
}

void FibreRecipe::validate() const {
  if (!finite_positive(diameter))
    throw Error(fmt::format("fibre diameter D = {} must be > 0", diameter), kWhere,
                "give the fibre diameter (the spherocylinder's D) as a positive length");
  lengths.validate(diameter);
  orientations.validate();
}

std::size_t fibre_count_for_measure(const Box& box, const FibreRecipe& recipe, double measure,
                                    const char* name) {
  recipe.validate();
  if (!finite_positive(measure))
    throw Error(fmt::format("{} = {} must be > 0", name, measure), kWhere,
                fmt::format("{} = N <v> / V sets how many fibres the box holds", name));
  const double mean_volume = recipe.lengths.mean_volume(recipe.diameter);
  const double n = std::round(measure * box.volume() / mean_volume);
  if (n < 1.0)
    throw Error(fmt::format("{} = {} is less than one fibre (mean volume {:.4g}) in a box of "
                            "volume {:.4g}",
                            name, measure, mean_volume, box.volume()),
                kWhere, fmt::format("raise {} or use a larger box", name));
  if (n > max_generated_fibres)
    throw Error(fmt::format("{} = {} in a box of volume {:.4g} is {:.3g} fibres, more than the "
                            "{:.0e} this generator makes",
                            name, measure, box.volume(), n, max_generated_fibres),
                kWhere, fmt::format("lower {} or use a smaller box", name));
  return static_cast<std::size_t>(n);
}

double fibre_generation_bytes(double count, bool overlap_free) {
  // The set (centre, axis, length, diameter) and the draws (length, axis); for the insertion
  // also the grid's copy (centre, axis, h, r), its links and cell heads (<= 2N + 1000), the
  // centres, the placing order and the placed flags.
  constexpr double set = 2 * sizeof(Vec3) + 2 * sizeof(double);
  constexpr double draws = sizeof(Vec3) + sizeof(double);
  constexpr double insertion = 2 * sizeof(Vec3) + 2 * sizeof(double) + sizeof(std::int64_t) +
                               2 * sizeof(std::int64_t) + sizeof(Vec3) + sizeof(std::size_t) + 1;
  return count * (set + draws + (overlap_free ? insertion : 0.0)) + (overlap_free ? 8000.0 : 0.0);
}

double spherocylinder_close_packing(double aspect_ratio) {
  if (!(aspect_ratio >= 1.0))
    throw Error(fmt::format("aspect ratio L/D = {} is below 1", aspect_ratio), kWhere);
  if (std::isinf(aspect_ratio)) return kPi / std::sqrt(12.0);
  const double l = aspect_ratio - 1.0;  // cylinder length over D
  return (kPi * l / 4.0 + kPi / 6.0) / (0.5 * std::sqrt(3.0) * (l + std::sqrt(2.0 / 3.0)));
}

FibreSet soft_core_fibres(const Box& box, const FibreRecipe& recipe, const FibreAmount& amount,
                          std::uint64_t seed, std::uint64_t realisation) {
  recipe.validate();
  const std::size_t n = requested_count(box, recipe, amount, "eta");
  const Draws draws = draw_lengths_and_axes(recipe, n, seed, realisation);
  check_box_fits(box, *std::max_element(draws.length.begin(), draws.length.end()), recipe);

  FibreSet out;
  out.box = box;
  out.centre.reserve(n);
  out.axis.reserve(n);
  out.length.reserve(n);
  out.diameter.reserve(n);
  const Vec3 size = box.lengths();
  for (std::size_t k = 0; k < n; ++k) {
    CounterRng rng = fibre_rng(seed, realisation, k, centre_draw(0));
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = box.lo()[d] + size[d] * rng.uniform();
    Image ignored{0, 0, 0};
    box.wrap(x, ignored);  // round-off in lo + L u can land on hi
    out.add(x, draws.axis[k], draws.length[k], recipe.diameter);
  }
  return out;
}

FibreSet overlap_free_fibres(const Box& box, const FibreRecipe& recipe, const FibreAmount& amount,
                             std::uint64_t seed, std::uint64_t realisation,
                             const OverlapFreeOptions& options) {
  recipe.validate();
  if (options.max_attempts_per_fibre == 0)
    throw Error("max_attempts_per_fibre = 0", kWhere, "allow at least one attempt per fibre");
  const std::size_t n = requested_count(box, recipe, amount, "phi");
  const double d = recipe.diameter;
  const double mean_volume = recipe.lengths.mean_volume(d);
  const double asked_phi = amount.kind == FibreAmount::Kind::volume_measure
                               ? amount.measure
                               : static_cast<double>(n) * mean_volume / box.volume();
  // Estimate, then refuse: no packing of these rods is denser than the close-packed one.
  const double densest = spherocylinder_close_packing(recipe.lengths.max_length() / d);
  if (asked_phi >= 0.99 * densest)
    throw Error(fmt::format("phi = {:.4g} is at or above 0.99 of the densest packing of these "
                            "spherocylinders ({:.4f}, aligned hexagonal layers): no random "
                            "insertion comes close",
                            asked_phi, densest),
                kWhere,
                "random sequential insertion of rods jams far lower (docs/fibres.md); lower phi");

  const Draws draws = draw_lengths_and_axes(recipe, n, seed, realisation);
  const double longest = *std::max_element(draws.length.begin(), draws.length.end());
  check_box_fits(box, longest, recipe);

  // Longest first (ties by index): the long fibres are the hard ones to place, and placing them
  // while the box is empty reaches a higher phi for polydisperse lengths.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return draws.length[a] > draws.length[b]; });

  FibreGrid grid(box, longest, n);
  std::vector<Vec3> centre(n);
  std::vector<bool> is_placed(n, false);
  const double radius = 0.5 * d;
  double placed_volume = 0.0;
  std::uint64_t attempts = 0;
  for (std::size_t placed = 0; placed < n; ++placed) {
    const std::size_t k = order[placed];
    FibreGrid::Placed candidate{{}, draws.axis[k], 0.5 * (draws.length[k] - d), radius};
    // On a bounded axis the whole fibre stays inside: its centre keeps half its extent along
    // that axis, h |u_d| + D/2, from both faces.
    Vec3 lo, width;
    for (int a = 0; a < 3; ++a) {
      const double margin =
          box.periodic(a) ? 0.0 : candidate.half_segment * std::abs(candidate.axis[a]) + radius;
      lo[a] = box.lo()[a] + margin;
      width[a] = box.length(a) - 2.0 * margin;
      if (!(width[a] >= 0.0))
        throw Error(fmt::format("fibre {} (L = {:.6g}) does not fit between the walls along {}, "
                                "{:.6g} apart",
                                k, draws.length[k], "xyz"[a], box.length(a)),
                    kWhere, "make the bounded box axis longer than the fibres");
    }
    bool done = false;
    for (std::uint64_t m = 0; m < options.max_attempts_per_fibre; ++m) {
      ++attempts;
      CounterRng rng = fibre_rng(seed, realisation, k, centre_draw(m));
      for (int a = 0; a < 3; ++a) candidate.centre[a] = lo[a] + width[a] * rng.uniform();
      Image ignored{0, 0, 0};
      box.wrap(candidate.centre, ignored);
      if (grid.overlaps(candidate)) continue;
      grid.add(candidate);
      centre[k] = candidate.centre;
      is_placed[k] = true;
      placed_volume += kPi * d * d * (draws.length[k] - d) / 4.0 + kPi * d * d * d / 6.0;
      done = true;
      break;
    }
    if (!done && options.keep_when_stalled) break;
    if (!done)
      throw Error(
          fmt::format("random sequential insertion stalled: fibre {} (L = {:.4g}) found no place "
                      "in {} attempts after {} of {} fibres were placed; phi reached {:.4f} of the "
                      "{:.4f} asked ({} attempts in all)",
                      k, draws.length[k], options.max_attempts_per_fibre, placed, n,
                      placed_volume / box.volume(), asked_phi, attempts),
          kWhere,
          fmt::format("random insertion jams: spheres (L/D = 1) at phi ~0.383 (Torquato, Uche "
                      "and Stillinger 2006), rods lower the longer they are (values measured here "
                      "in docs/fibres.md); densest packing for L/D = {:.3g} is {:.3f}. Lower phi, "
                      "use a larger box (a box a few L wide jams earlier), start from the "
                      "nematic lattice (aligned rods pack far denser), or allow more "
                      "attempts per fibre (max_attempts; it buys little near the jam)",
                      longest / d, densest));
  }

  FibreSet out;
  out.box = box;
  const auto n_placed =
      static_cast<std::size_t>(std::count(is_placed.begin(), is_placed.end(), true));
  out.centre.reserve(n_placed);
  out.axis.reserve(n_placed);
  out.length.reserve(n_placed);
  out.diameter.reserve(n_placed);
  for (std::size_t k = 0; k < n; ++k)
    if (is_placed[k]) out.add(centre[k], draws.axis[k], draws.length[k], d);
  return out;
}

}  // namespace mesopart
