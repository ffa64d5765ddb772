// Comm: the interface through which the force evaluation gets its ghosts and gives their
// forces back. `build` wraps locals into the box and makes the ghost copies a pair loop needs
// (within `ghost_width` of a face); `update_ghosts` moves the ghosts with their sources between
// builds; `fold_forces` adds ghost forces and torques back onto their owners (for half lists,
// Newton's third law across the boundary). SerialComm (periodic images in one process) is the
// one implementation today; an MPI Comm (ghosts from neighbouring ranks, migration, reductions)
// is meant to sit beside it. Callers hold a `const Comm&`; ForceEvaluator owns the instance.
#pragma once
#include "mesopart/core/box.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

class Comm {
 public:
  virtual ~Comm() = default;
  /// Wraps locals, discards old ghosts and makes new ones. Throws Error when the ghosts
  /// cannot be made (a periodic axis shorter than the ghost width).
  virtual void build(ParticleData& p, const Box& box, double ghost_width) const = 0;
  /// Refreshes ghost positions, velocities and angular velocities from their owners.
  virtual void update_ghosts(ParticleData& p, const Box& box) const = 0;
  /// Adds each ghost's force and torque to its owner, then zeroes them on the ghost.
  virtual void fold_forces(ParticleData& p) const = 0;
};

}  // namespace mesopart
