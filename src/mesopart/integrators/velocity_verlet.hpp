// Velocity Verlet (NVE): v += dt/2 f/m; x += dt v; forces; v += dt/2 f/m.
// Time reversible and symplectic; energy error bounded and O(dt^2).
#pragma once
#include "mesopart/integrators/integrator.hpp"

namespace mesopart {

class VelocityVerlet : public Integrator {
 public:
  std::string name() const override { return "nve"; }
  void initial_integrate(System& system) override;
  void final_integrate(System& system, const ForceTally& tally) override;

 protected:
  static void half_kick(System& system);
};

}  // namespace mesopart
