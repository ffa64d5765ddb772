// ShardlowS1, integrator style "shardlow": Shardlow's S1 splitting for DPD (T. Shardlow, SIAM
// J. Sci. Comput. 24, 1267 (2003); Nikunen, Karttunen & Vattulainen, CPC 153, 407 (2003)).
// Each step first integrates the dissipative + random pair terms over dt, pair by pair in a
// fixed order (two dt/2 halves, the second implicit in the friction, so exact momentum
// conservation and stability at large dt), then velocity Verlet for the conservative forces.
#pragma once
#include <vector>

#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/dpd_thermostat.hpp"

namespace mesopart {

class ShardlowS1 final : public VelocityVerlet {
 public:
  /// Takes over D + R from `thermostat` (switches it off: it stays in the Simulation only
  /// so its cut-off keeps the pairs listed). `thermostat` must outlive this integrator (a
  /// Simulation destroys its integrator before its interactions).
  explicit ShardlowS1(DpdThermostat& thermostat);
  std::string name() const override { return "shardlow"; }

  /// The D + R sweep over every listed pair within r_c, serially, in list order (row i,
  /// then its neighbours in storage order): each pair sees the velocities its predecessors
  /// left, so a fixed order is what makes runs reproducible. For each pair, with
  /// e = r_hat_ij, u = e . v_ij, g = gamma w_D dt / 2, s = sigma w_R theta_ij sqrt(dt) / 2
  /// (theta_ij = DpdThermostat::pair_random at step system.step + 1, the step being made, as
  /// its force evaluation would use):
  ///   impulse = s - g u;                                  v_i += e impulse/m_i, v_j -= ...
  ///   impulse = (s - g u') / (1 + g (1/m_i + 1/m_j));     v_i += e impulse/m_i, v_j -= ...
  /// A ghost j stands for its source: the source's velocity is read and updated.
  void pair_sweep(System& system, const NeighborList& list) override;

 private:
  DpdThermostat* thermostat_;
};

}  // namespace mesopart
