// Berendsen thermostat on top of velocity Verlet (NVT, weak coupling): after each step the
// velocities are scaled by lambda = sqrt(1 + (dt/tau)(T0/T - 1)), so T relaxes to T0 as
// exp(-t/tau). It does not sample the canonical ensemble exactly; use it to equilibrate.
#pragma once
#include "mesopart/integrators/velocity_verlet.hpp"

namespace mesopart {

class Berendsen : public VelocityVerlet {
 public:
  /// target_kT in energy units (k_B = 1), tau in time units (tau > 0).
  Berendsen(double target_kT, double tau);
  std::string name() const override { return "berendsen"; }
  void final_integrate(System& system, const ForceTally& tally) override;
  double target_kT() const { return target_kT_; }
  double tau() const { return tau_; }

 private:
  double target_kT_, tau_;
};

}  // namespace mesopart
