// Packing fraction: the volume of the spheres that lies inside a region, over the region's
// volume, with exact sphere-box intersection volumes (no voxels, no centre counting), so a
// region of any size and placement gives the true solid fraction. A z-profile of exact slab
// volumes is beside it for plots of layering near walls and substrates.
#pragma once
#include <optional>
#include <utility>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// The exact volume of the intersection of the ball |x - centre| <= radius with the box
/// [lo, hi] (any placement: inside, cut by faces, edges or corners, box inside the sphere).
/// Closed forms where they exist: 0 (disjoint), 4/3 pi r^3 (inside), the box volume (box
/// inside the ball), and the cap/slab formula when only one axis cuts the sphere. Otherwise
/// V = integral over z of the exact area of the disc (radius sqrt(r^2 - z^2)) cut by the
/// rectangle (closed form: piecewise integral of the clipped chord), evaluated by globally
/// adaptive 7-15 Gauss-Kronrod quadrature. z is split at every kink of the area (where the
/// circle meets an edge line or a corner), and each piece is mapped by z = a + (b-a)u^2(3-2u),
/// which turns the (z - z_kink)^{3/2} behaviour there into a smooth function of u. The summed
/// Kronrod-Gauss difference is driven below max(1e-13 V, 1e-14 r^3) (at most 200 intervals;
/// typically 1-3 per piece, ~15 us a call); the tests check 1e-10 relative against exact cases
/// (observed ~1e-15). Slivers thinner than ~1e-4 r lose relative accuracy as eps * r / thickness
/// (cancellation in the segment areas; the absolute error stays ~1e-14 r^3). radius >= 0, lo <= hi.
double sphere_box_volume(const Vec3& centre, double radius, const Vec3& lo, const Vec3& hi);

struct PackingOptions {
  /// The region [lo, hi]; default (nullopt) the whole box. It may extend past the box on a
  /// periodic axis (images fill it); past a bounded face it simply holds empty space.
  std::optional<std::pair<Vec3, Vec3>> region;
  /// Which species count: empty counts all; else count_species[s] for species s (it must have
  /// an entry for every species present).
  std::vector<bool> count_species;
};

/// Sum over local particles of the volume of each sphere inside the region, divided by the
/// region's volume. On periodic axes every periodic image of a sphere that reaches the region
/// adds its part (so a sphere crossing the box edge counts fully in the whole-box region).
/// Ghosts are ignored (the images are made here). The sum is block_sum: bit-identical for any
/// number of threads.
double packing_fraction(const ParticleData& p, const Box& box, const PackingOptions& opt = {});

/// The packing fraction of n_bins equal slabs of the region along `axis` (0, 1, 2), each from
/// exact sphere-slab volumes. Bin k spans region.lo + [k, k+1) * width along the axis. The mean
/// of the bins equals packing_fraction for the same region (to rounding).
std::vector<double> packing_profile(const ParticleData& p, const Box& box, int axis, int n_bins,
                                    const PackingOptions& opt = {});

}  // namespace mesopart
