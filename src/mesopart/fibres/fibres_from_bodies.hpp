// The fibres of a simulation or of a saved trajectory as a FibreSet: each rigid rod of fused
// spheres (bodies/shape.hpp rod_of_spheres, or any body whose spheres lie on one line) is the
// spherocylinder that wraps its spheres. So the network analyses run the same on a live run
// ([analysis.fibre_network]) and afterwards (`mesopart analyze fibres TRAJ`).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "mesopart/fibres/fibre_set.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Bodies `bodies` (indices into system.bodies) as fibres: the centre is the centre of mass,
/// the axis the body z axis in the space frame, L the body type's length (BodyData::type_length:
/// a rod's L, tip to tip) and D = L minus the span of the member centres along z. Throws Error
/// (naming `where` and the body type) for a body whose members are not on its z axis,
/// symmetric about the centre of mass, or leave D <= 0: only rods make fibres.
FibreSet fibres_from_bodies(const System& system, const std::vector<std::size_t>& bodies,
                            const std::string& where);

/// The same from a trajectory frame written by mesopart (body:I:1 column, image:I:3 for
/// unwrapping and radius:R:1): the spheres of each body >= 0 (in body order) are unwrapped, the
/// axis is the direction of their line (principal axis of the centres) and the segment spans
/// their projections. Throws Error when the columns are missing, when there are no bodies, or when
/// a body's spheres are not on one line (within 1e-6 of its length).
FibreSet fibres_from_frame(const Frame& frame, const std::string& where);

}  // namespace mesopart
