#include "mesopart/particles/substrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

const char* const kWhere = "substrate sheet";
// A length ratio that is an integer in exact arithmetic may land a hair below it in floating
// point; this keeps floor() from dropping a whole column there (the pitch is then smaller than
// the nominal one by round-off only).
constexpr double kCountSlack = 1e-9;
// More spheres than this is a mistake in the input, not a sheet (and would exhaust memory).
constexpr double kMaxSpheres = 1e9;

bool finite_positive(double v) {
  return v > 0.0 && std::isfinite(v);
}

// How one axis of the sheet is laid out: `count` sites from `first`, `pitch` apart.
struct AxisPlan {
  int count = 0;
  double pitch = 0.0;
  double first = 0.0;
  bool seamless = false;
};

// A seamless (periodic, fully spanned) axis: the largest count, a multiple of `multiple`, whose
// pitch L / count is not below the nominal pitch.
AxisPlan seamless_axis(double lo, double length, double nominal_pitch, int multiple, char axis,
                       const std::string& what) {
  const double fit = std::floor(length / nominal_pitch * (1.0 + kCountSlack) / multiple);
  if (fit < 1.0)
    throw Error(fmt::format("the periodic box is {} long along {}, too short for {} {} apart "
                            "(a seamless sheet needs at least {})",
                            length, axis, what, nominal_pitch, multiple * nominal_pitch),
                kWhere, "make the box longer along that axis or the spacing smaller");
  if (fit * multiple > kMaxSpheres)
    throw Error(fmt::format("{} {} apart along {} would be {:.3g} of them", what, nominal_pitch,
                            axis, fit * multiple),
                kWhere, "use a larger spacing");
  AxisPlan plan;
  plan.count = static_cast<int>(fit) * multiple;
  plan.pitch = length / plan.count;
  plan.first = lo;  // the caller offsets rows and columns inside the first pitch
  plan.seamless = true;
  return plan;
}

// A bounded axis (or a region narrower than the box): spheres wholly inside [lo, hi), at the
// nominal pitch (the caller centres the pattern in the region).
AxisPlan bounded_axis(double lo, double hi, double radius, double nominal_pitch, char axis) {
  const double usable = (hi - lo) - 2.0 * radius;
  if (usable < -kCountSlack * (hi - lo))
    throw Error(fmt::format("the sheet region is {} wide along {}, too narrow for a sphere of "
                            "radius {}",
                            hi - lo, axis, radius),
                kWhere, "widen the region (or the box) or use smaller spheres");
  const double fit = std::floor(std::max(0.0, usable) / nominal_pitch * (1.0 + kCountSlack));
  if (fit + 1.0 > kMaxSpheres)
    throw Error(fmt::format("spheres {} apart along {} would be {:.3g} of them", nominal_pitch,
                            axis, fit + 1.0),
                kWhere, "use a larger spacing");
  AxisPlan plan;
  plan.count = static_cast<int>(fit) + 1;
  plan.pitch = nominal_pitch;
  plan.first = lo + radius;
  return plan;
}

}  // namespace

SheetLayout plan_substrate_sheet(const Box& box, const SheetOptions& options) {
  const double r = options.radius;
  if (!finite_positive(r)) throw Error(fmt::format("sphere radius {} must be positive", r), kWhere);
  if (!finite_positive(options.mass))
    throw Error(fmt::format("sphere mass {} must be positive", options.mass), kWhere,
                "a frozen species has infinite mass in contacts whatever this value is");
  if (!(options.spacing >= 0.0 && std::isfinite(options.spacing)))
    throw Error(
        fmt::format("spacing {} must be zero (touching spheres) or positive", options.spacing),
        kWhere);
  const double a = options.spacing == 0.0 ? 2.0 * r : options.spacing;
  if (a < 0.1 * r)
    throw Error(fmt::format("spacing {} is below a tenth of the radius {}: the spheres would all "
                            "but coincide",
                            a, r),
                kWhere, "use a spacing between radius / 10 and 2 radius (2 radius: touching)");
  const Vec3 lo = options.region ? options.region->first : box.lo();
  const Vec3 hi = options.region ? options.region->second : box.hi();
  for (int d = 0; d < 2; ++d)
    if (!(std::isfinite(lo[d]) && std::isfinite(hi[d]) && lo[d] >= box.lo()[d] &&
          hi[d] <= box.hi()[d] && lo[d] < hi[d]))
      throw Error(fmt::format("sheet region [{}, {}) along {} must be a non-empty part of the box "
                              "[{}, {})",
                              lo[d], hi[d], "xy"[d], box.lo()[d], box.hi()[d]),
                  kWhere, "shrink the region or enlarge the box");
  if (!(options.z >= box.lo().z && options.z < box.hi().z))
    throw Error(fmt::format("sheet height z = {} lies outside the box [{}, {})", options.z,
                            box.lo().z, box.hi().z),
                kWhere);

  const bool hexagonal = options.lattice == SheetOptions::Lattice::hexagonal;
  const double nominal_row_pitch = hexagonal ? a * std::sqrt(3.0) / 2.0 : a;
  auto spans_periodic = [&](int d) {
    return box.periodic(d) && lo[d] == box.lo()[d] && hi[d] == box.hi()[d];
  };

  AxisPlan px = spans_periodic(0) ? seamless_axis(lo.x, hi.x - lo.x, a, 1, 'x', "spheres")
                                  : bounded_axis(lo.x, hi.x, r, a, 'x');
  AxisPlan py = spans_periodic(1) ? seamless_axis(lo.y, hi.y - lo.y, nominal_row_pitch,
                                                  hexagonal ? 2 : 1, 'y', "rows")
                                  : bounded_axis(lo.y, hi.y, r, nominal_row_pitch, 'y');
  const bool has_shifted_rows = hexagonal && py.count >= 2;

  // Sites per row: even rows always px.count; shifted (odd) hexagonal rows on a bounded x axis
  // lose their last sphere when the half-pitch shift would push it out of the region.
  int odd_count = px.count;
  if (px.seamless) {
    // Even rows at (k + 1/4) pitch, odd ones at (k + 3/4): symmetric, all inside [lo, hi).
    px.first = lo.x + (hexagonal ? 0.25 : 0.5) * px.pitch;
  } else {
    const double usable = std::max(0.0, (hi.x - lo.x) - 2.0 * r);
    const double slack = usable - (px.count - 1) * px.pitch;
    double span = (px.count - 1) * px.pitch;
    if (has_shifted_rows) {
      if (slack >= 0.5 * px.pitch * (1.0 - kCountSlack)) {
        span += 0.5 * px.pitch;
      } else {
        odd_count = px.count - 1;
        if (odd_count == 0)
          throw Error(fmt::format("the sheet region is {} wide along x: a hexagonal sheet of "
                                  "several rows needs room for its rows' half-spacing shift ({})",
                                  hi.x - lo.x, 2.0 * r + 0.5 * a),
                      kWhere, "widen the region along x, or use the square lattice");
      }
    }
    px.first += 0.5 * std::max(0.0, usable - span);
  }
  if (py.seamless) {
    py.first = lo.y + 0.5 * py.pitch;
  } else {
    const double usable = std::max(0.0, (hi.y - lo.y) - 2.0 * r);
    py.first += 0.5 * std::max(0.0, usable - (py.count - 1) * py.pitch);
  }
  const double spheres = static_cast<double>(px.count) * py.count;
  const double most = std::min(kMaxSpheres, options.max_spheres);
  if (spheres > most)
    throw Error(options.max_spheres < kMaxSpheres
                    ? fmt::format("the sheet would hold {:.3g} spheres, but only {:.0f} fit in "
                                  "the memory this process can allocate",
                                  spheres, std::floor(most))
                    : fmt::format("the sheet would hold {:.3g} spheres, more than the {:.0e} a "
                                  "sheet may have",
                                  spheres, kMaxSpheres),
                kWhere, "use larger spheres, a larger spacing or a smaller region");

  SheetLayout layout;
  layout.columns = px.count;
  layout.rows = py.count;
  layout.spacing = px.pitch;
  layout.row_spacing = py.pitch;
  layout.seamless_x = px.seamless;
  layout.seamless_y = py.seamless;
  layout.positions.reserve(static_cast<std::size_t>(px.count) * static_cast<std::size_t>(py.count));
  for (int j = 0; j < py.count; ++j) {
    const bool shifted = has_shifted_rows && j % 2 == 1;
    const double y = py.first + j * py.pitch;
    const double x0 = px.first + (shifted ? 0.5 * px.pitch : 0.0);
    const int n = shifted ? odd_count : px.count;
    for (int k = 0; k < n; ++k) layout.positions.push_back({x0 + k * px.pitch, y, options.z});
  }

  // Nearest-neighbour distance over the neighbour kinds the sheet actually has.
  double nearest = std::numeric_limits<double>::infinity();
  if (px.count >= 2 || px.seamless) nearest = std::min(nearest, px.pitch);
  if (py.count >= 2 || py.seamless)
    nearest = std::min(nearest, has_shifted_rows ? std::hypot(0.5 * px.pitch, py.pitch) : py.pitch);
  layout.nearest_neighbor_distance = std::isfinite(nearest) ? nearest : 0.0;
  return layout;
}

std::size_t add_substrate_sheet(System& system, const SheetOptions& options) {
  ParticleData& p = system.particles;
  if (p.n_ghost() != 0)
    throw Error("cannot add a substrate sheet while ghosts exist", kWhere,
                "add it before the first neighbour-list build");
  if (options.species < 0 ||
      (system.species.size() > 0 && options.species >= system.species.size()))
    throw Error(fmt::format("species index {} is not defined ({} species)", options.species,
                            system.species.size()),
                kWhere);
  const SheetLayout layout = plan_substrate_sheet(system.box, options);
  const std::int64_t first_tag = p.next_tag();
  for (std::size_t k = 0; k < layout.positions.size(); ++k)
    p.add(layout.positions[k], {}, options.mass, options.radius, options.species,
          first_tag + static_cast<std::int64_t>(k));
  return layout.positions.size();
}

}  // namespace mesopart
