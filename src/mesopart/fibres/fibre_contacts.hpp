// Fibre contacts: every pair of fibres (and every periodic image of a pair) whose surfaces are
// within the connectivity (tunnelling) distance delta of each other — the bonds of the
// electrical network that fibres/fibre_clusters and the conductance solve work on.
//
// Two spherocylinders connect when gap = |closest points of their axis segments| - (D_i + D_j)/2
// <= delta (gap < 0 is an overlap: soft-core fibres interpenetrate). The search is a cell list
// (cells of edge >= (L_max + delta) / 2, a 5 x 5 x 5 stencil culled per fibre by distance), so
// it is O(N) at any density.
//
// Periodic images. Centres are first folded into the box on periodic axes (fold_fibre_centres);
// a contact's shift refers to those FOLDED centres: the copy of fibre j at
//   folded_j + (shift_x L_x, shift_y L_y, shift_z L_z)
// is the one touching fibre i at folded_i. In a box shorter than three cells along a periodic
// axis (box length < 3 (L_max + delta)) one pair can meet through two images; every image within
// reach is found and is its own contact (such a pair closes a loop around the box). Bounded
// axes have no images (shift 0) and may hold fibres anywhere, inside the box or not.
#pragma once
#include <cstddef>
#include <vector>

#include "mesopart/core/vec3.hpp"
#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

/// Surface-to-surface distance of two spherocylinders: centres c, unit axes u, half segments
/// h = (L - D) / 2 and diameters d. The one connectivity test of the code: gap <= delta.
double spherocylinder_gap(const Vec3& c0, const Vec3& u0, double h0, double d0, const Vec3& c1,
                          const Vec3& u1, double h1, double d1);

/// The centres folded into [lo, hi) on the periodic axes of fibres.box (unchanged on bounded
/// axes): the positions that FibreContact::shift refers to.
std::vector<Vec3> fold_fibre_centres(const FibreSet& fibres);

/// Every contact (gap <= delta) of fibres, images included, each once with i < j, sorted by
/// (i, j, shift). Calls check_fibres first (delta >= 0, L >= D, box longer than L_max + delta on
/// periodic axes) and throws Error on a non-finite centre or axis. The result does not depend on
/// the number of threads. Memory: O(N + contacts).
std::vector<FibreContact> find_fibre_contacts(const FibreSet& fibres, double delta);

}  // namespace mesopart
