// SerialComm: periodic-image ghosts for one process. `build` wraps locals into the box and
// appends ghost copies of every particle within `ghost_width` of a periodic face (images of
// images too, so edges and corners are covered); `update_ghosts` moves ghosts with their
// sources between builds; `fold_forces` adds ghost forces and torques back onto their sources
// (for half lists with Newton's third law across the boundary). An MPI Comm will sit beside
// this one with the same three calls.
#pragma once
#include "mesopart/core/box.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

class SerialComm {
 public:
  /// Wraps locals, discards old ghosts and makes new ones. Throws if a periodic axis is
  /// shorter than the ghost width (a particle would need to see two images of one neighbour).
  void build(ParticleData& p, const Box& box, double ghost_width) const;
  /// Moves ghosts to x[source] + shift * L and copies source velocities and angular velocities.
  void update_ghosts(ParticleData& p, const Box& box) const;
  /// Adds each ghost's force and torque to its source, then zeroes them on the ghost.
  void fold_forces(ParticleData& p) const;
};

}  // namespace mesopart
