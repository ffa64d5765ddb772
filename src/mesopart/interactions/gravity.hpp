// Gravity ("gravity"): a uniform acceleration g on every particle, F_i = m_i g, with potential
// energy U = -sum_i m_i g . x_i (x unwrapped with the image counts, so the energy is continuous
// across periodic faces). An external field: it adds no virial.
#pragma once
#include <string>

#include "mesopart/interactions/interaction.hpp"

namespace mesopart {

class Gravity final : public Interaction {
 public:
  /// Throws Error (where "gravity") for a non-finite acceleration.
  explicit Gravity(Vec3 acceleration);

  std::string name() const override { return "gravity"; }
  double cutoff(int, int) const override { return 0.0; }
  /// Adds m_i g to every local (frozen species too: their integrator ignores forces); with
  /// flags.energy adds -m_i g . x_unwrapped, summed in fixed blocks (thread-count independent).
  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override;

  const Vec3& acceleration() const { return acceleration_; }

 private:
  Vec3 acceleration_;
};

}  // namespace mesopart
