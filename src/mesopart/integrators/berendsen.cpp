#include "mesopart/core/parallel.hpp"
#include "mesopart/integrators/berendsen.hpp"

#include <cmath>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/kinetic.hpp"

namespace mesopart {

Berendsen::Berendsen(double target_kT, double tau) : target_kT_(target_kT), tau_(tau) {
  if (!(target_kT > 0)) throw Error("Berendsen target temperature must be > 0", "integrator.kT");
  if (!(tau > 0)) throw Error("Berendsen time constant tau must be > 0", "integrator.tau");
}

void Berendsen::final_integrate(System& system, const ForceTally& tally) {
  VelocityVerlet::final_integrate(system, tally);
  ParticleData& p = system.particles;
  const double t = temperature(p, system.constrained_dof);
  if (!(t > 0)) return;  // nothing moves yet: scaling cannot heat it
  const double lambda2 = 1.0 + (system.dt / tau_) * (target_kT_ / t - 1.0);
  const double lambda = std::sqrt(std::max(lambda2, 0.0));
  const std::size_t n = p.n_local();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) p.v[i] *= lambda;
}

}  // namespace mesopart
