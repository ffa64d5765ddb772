// SerialComm: the Comm of one process, ghosts are periodic images. `build` wraps locals into
// the box and appends ghost copies of every particle within `ghost_width` of a periodic face
// (images of images too, so edges and corners are covered); a ghost is identified by its
// local source index and shift (ParticleData::ghost_source, ghost_shift). `update_ghosts`
// moves ghosts to x[source] + shift * L; `fold_forces` adds ghost forces and torques back onto
// their sources, in ghost order (serial, so the sums do not depend on the thread count).
#pragma once
#include "mesopart/comm/comm.hpp"

namespace mesopart {

class SerialComm final : public Comm {
 public:
  /// Throws if a periodic axis is shorter than the ghost width (a particle would need to see
  /// two images of one neighbour).
  void build(ParticleData& p, const Box& box, double ghost_width) const override;
  /// Moves ghosts to x[source] + shift * L and copies source velocities and angular velocities.
  void update_ghosts(ParticleData& p, const Box& box) const override;
  /// Adds each ghost's force and torque to its source, then zeroes them on the ghost.
  void fold_forces(ParticleData& p) const override;
};

}  // namespace mesopart
