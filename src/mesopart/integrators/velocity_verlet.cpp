#include "mesopart/core/parallel.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"

namespace mesopart {

void VelocityVerlet::half_kick(System& system) {
  ParticleData& p = system.particles;
  const double half_dt = 0.5 * system.dt;
  const std::size_t n = p.n_local();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) p.v[i] += p.f[i] * (half_dt / p.mass[i]);
}

void VelocityVerlet::initial_integrate(System& system) {
  half_kick(system);
  ParticleData& p = system.particles;
  const double dt = system.dt;
  const std::size_t n = p.n_local();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) p.x[i] += p.v[i] * dt;
}

void VelocityVerlet::final_integrate(System& system, const ForceTally&) { half_kick(system); }

}  // namespace mesopart
