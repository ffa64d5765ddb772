// Substrate sheets for DEM: a flat layer of equal spheres at one height (hexagonal or square
// lattice, touching or fused), meant for a frozen species that grains settle onto. On periodic
// x and y the sheet is seamless: the lattice spacing is stretched until it tiles the box.
#pragma once
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

struct SheetOptions {
  enum class Lattice { hexagonal, square };
  double radius = 0.5;  ///< sphere radius (> 0)
  double mass = 1.0;    ///< sphere mass (> 0; a frozen species has infinite mass in contacts)
  int species = 0;
  double z = 0.0;  ///< height of the sphere centres (inside the box)
  /// Nominal centre-to-centre spacing; 0 means 2 radius (touching); less than 2 radius fuses
  /// the spheres into a bumpy plate. Must be 0 or at least radius / 10.
  double spacing = 0.0;
  Lattice lattice = Lattice::hexagonal;
  /// x-y extent (lo, hi) of the sheet, z ignored; default the whole box.
  std::optional<std::pair<Vec3, Vec3>> region;
  /// A sheet of more spheres is refused before any is placed (the TOML builder sets it from
  /// the memory this process can allocate; never above 1e9).
  double max_spheres = 1e9;
};

/// Where the spheres of a sheet go, and the spacings actually used.
///
/// Rule per axis (x: along a row, y: across rows). A hexagonal sheet has rows along x with
/// neighbours `spacing` apart and rows spacing * sqrt(3)/2 apart, every other row shifted by
/// half a spacing; a square sheet has both pitches equal to the spacing.
///  - Seamless axis (periodic in the box and the region spans the whole box): the count is
///    n = floor(L / pitch) (>= 1; for hexagonal rows the largest even n, >= 2, since the row
///    shift repeats only every second row) and the pitch becomes L / n: the smallest stretch
///    factor >= 1 that tiles the box, so the neighbour across the seam sits exactly one pitch
///    away. x and y are stretched independently, so a sheet in an incommensurate box is
///    slightly anisotropic (each factor is below 1 + pitch / L).
///  - Otherwise (bounded axis, or a region narrower than the box): spheres lie wholly inside
///    the region, at the nominal pitch, centred in it.
/// No pitch is ever smaller than the nominal one, so no two spheres overlap more than asked.
struct SheetLayout {
  std::vector<Vec3> positions;  ///< sphere centres, rows in increasing y, x increasing in a row
  int columns = 0;              ///< spheres in a full row
  int rows = 0;
  double spacing = 0.0;      ///< centre distance of neighbours within a row (x), as used
  double row_spacing = 0.0;  ///< distance between rows (y), as used
  /// Smallest centre-to-centre distance in the sheet (periodic images included on seamless
  /// axes): min(spacing, hypot(spacing/2, row_spacing)) hexagonal, min(spacing, row_spacing)
  /// square. Equals the nominal spacing when the box is commensurate or an axis is bounded.
  double nearest_neighbor_distance = 0.0;
  bool seamless_x = false, seamless_y = false;
};

/// The layout `add_substrate_sheet` would build, without touching a System. Throws Error for
/// radius <= 0, spacing < 0 or below radius / 10, mass <= 0, a region outside the box or
/// empty, z outside the box, or a sheet that would not hold a single sphere (or, hexagonal and
/// seamless along y, two rows).
SheetLayout plan_substrate_sheet(const Box& box, const SheetOptions& options);

/// Adds the sheet's spheres to the System's locals with zero velocity and returns how many it
/// added; tags continue from next_tag() in layout order. The species must exist (when the
/// table is not empty) and no ghosts may exist. Use plan_substrate_sheet for the spacing used.
std::size_t add_substrate_sheet(System& system, const SheetOptions& options);

}  // namespace mesopart
