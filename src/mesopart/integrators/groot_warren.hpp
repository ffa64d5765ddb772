// GrootWarrenVerlet, integrator style "dpd_vv": Groot & Warren's modified velocity Verlet for
// DPD (J. Chem. Phys. 107, 4423 (1997), eq. 18), where forces depend on velocities:
//   x += dt v + dt^2/2 f/m;  v~ = v + lambda dt f/m;  f = f(x, v~);  v += dt/2 (f_old + f)/m.
// lambda = 0.5 is exactly (bit for bit) velocity Verlet; Groot & Warren recommend 0.65.
#pragma once
#include <cstdint>
#include <vector>

#include "mesopart/integrators/integrator.hpp"

namespace mesopart {

class GrootWarrenVerlet final : public Integrator {
 public:
  /// lambda in [0, 1] (Error otherwise): the share of dt/m f used to predict the velocities
  /// the force evaluation sees.
  explicit GrootWarrenVerlet(double lambda);
  std::string name() const override { return "dpd_vv"; }
  double lambda() const { return lambda_; }

  /// Drift with the half-kicked velocity v + dt/2 f/m (kept aside), then sets p.v to the
  /// predicted v + lambda dt f/m for the force evaluation.
  void initial_integrate(System& system) override;
  /// v = (kept half-kicked velocity) + dt/2 f_new/m.
  void final_integrate(System& system, const ForceTally& tally) override;

  /// The forces at the end of the last step: with velocity-dependent (DPD) forces they
  /// were evaluated from the predicted velocities and at the step's random numbers, so a
  /// resumed run cannot recompute them from the saved state; they are saved here and
  /// replace the resumed set-up's evaluation at the first step.
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

 private:
  double lambda_;
  // Per-step scratch: the half-kicked velocities of initial_integrate, with the tags they
  // belong to (a spatial sort during the force evaluation may reorder the particles).
  std::vector<Vec3> kept_velocity_;
  std::vector<std::int64_t> kept_tag_;
  // Forces of the saved step, by tag, to restore after a resume (empty otherwise).
  std::vector<Vec3> resumed_force_;
  std::vector<std::int64_t> resumed_tag_;
  // The forces as the last step left them (what save_state writes): copied in
  // final_integrate, since a later compute_forces (an observer, a resumed set-up) may
  // overwrite p.f without the predicted velocities.
  std::vector<Vec3> last_force_;
  std::vector<std::int64_t> last_tag_;
};

}  // namespace mesopart
