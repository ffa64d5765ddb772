// Crystal lattices for initial configurations: simple cubic, body-centred and face-centred
// cubic sites, a lattice constant for a target number density, and a lattice that fills a
// box with at least n sites. Only positions are made; the caller adds particles to a System.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

enum class LatticeType { sc, bcc, fcc };

/// Sites per cubic unit cell: sc 1, bcc 2, fcc 4.
int sites_per_cell(LatticeType type);
/// Nearest-neighbour distance in units of the lattice constant: sc 1, bcc sqrt(3)/2, fcc 1/sqrt(2).
double nearest_neighbor_distance_factor(LatticeType type);
/// "sc", "bcc", "fcc".
std::string lattice_name(LatticeType type);
/// Parses "sc" / "bcc" / "fcc"; throws Error naming the choices otherwise.
LatticeType lattice_type_from_name(const std::string& name);

/// Lattice constant a whose lattice has `number_density` sites per unit volume.
double lattice_constant_for_density(LatticeType type, double number_density);

/// cells[0] x cells[1] x cells[2] unit cells of side a starting at `origin`: sites
/// origin + a * (cell + basis). Ordered z-major over cells (x fastest), basis innermost.
std::vector<Vec3> lattice_positions(LatticeType type, std::array<int, 3> cells,
                                    double lattice_constant, Vec3 origin = {});

/// Cell counts per axis for `lattice_for_count`: the smallest counts, kept proportional to
/// the box lengths (so the spacing is nearly equal on all axes), holding >= n sites.
std::array<int, 3> lattice_cells_for_count(LatticeType type, std::size_t n, const Box& box);

/// The first n sites of a lattice that fills `box` exactly (spacing box.length(d) / cells[d]
/// per axis, so the lattice is periodic with the box). The lattice is shifted by a quarter
/// spacing (half for sc) from box.lo, so sites sit symmetrically and away from the faces.
/// E.g. 4000 fcc sites in a cube are 10 x 10 x 10 cells. All sites lie inside [lo, hi).
std::vector<Vec3> lattice_for_count(LatticeType type, std::size_t n, const Box& box);

}  // namespace mesopart
