// NveSphere ("nve_sphere"): velocity Verlet for the translation and rotation of spheres (DEM):
// v += dt/2 f/m, omega += dt/2 torque/I with I = (2/5) m r^2; x += dt v; forces; both kicks again.
// Spheres of a frozen species ignore forces and move at their species' prescribed velocity.
#pragma once
#include <vector>

#include "mesopart/integrators/integrator.hpp"

namespace mesopart {

/// Moment of inertia of a solid sphere, (2/5) m r^2.
inline double sphere_moment_of_inertia(double mass, double radius) {
  return 0.4 * mass * radius * radius;
}

class NveSphere final : public Integrator {
 public:
  std::string name() const override { return "nve_sphere"; }
  /// Half kick of v and omega with the old force and torque, then x += dt v. A frozen
  /// particle instead gets v = move_velocity when system.time (the start of this step) >=
  /// move_start, else v = 0, then x += dt v and omega = 0: the force evaluation of this step
  /// (contact damping, friction) then reads the velocity it actually moves with.
  void initial_integrate(System& system) override;
  /// Second half kick of v and omega; frozen particles keep the velocity set above.
  void final_integrate(System& system, const ForceTally& tally) override;

 private:
  /// One flag per species (a particle whose species is not in the table is free).
  static std::vector<char> frozen_flags(const System& system);
  static void half_kick(System& system, const std::vector<char>& frozen);
};

}  // namespace mesopart
