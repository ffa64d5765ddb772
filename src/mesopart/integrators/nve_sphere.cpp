#include "mesopart/integrators/nve_sphere.hpp"

#include "mesopart/core/parallel.hpp"

namespace mesopart {

namespace {

bool is_frozen(const std::vector<char>& frozen, int species) {
  return species >= 0 && static_cast<std::size_t>(species) < frozen.size() &&
         frozen[static_cast<std::size_t>(species)] != 0;
}

}  // namespace

std::vector<char> NveSphere::frozen_flags(const System& system) {
  std::vector<char> frozen(static_cast<std::size_t>(system.species.size()), 0);
  for (int k = 0; k < system.species.size(); ++k)
    frozen[static_cast<std::size_t>(k)] = system.species[k].frozen ? 1 : 0;
  return frozen;
}

void NveSphere::half_kick(System& system, const std::vector<char>& frozen) {
  ParticleData& p = system.particles;
  const double half_dt = 0.5 * system.dt;
  const std::size_t n = p.n_local();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_frozen(frozen, p.species[i])) continue;
    p.v[i] += p.f[i] * (half_dt / p.mass[i]);
    // A point particle (r = 0) has no moment of inertia and does not rotate.
    const double inertia = sphere_moment_of_inertia(p.mass[i], p.radius[i]);
    if (inertia > 0.0) p.omega[i] += p.torque[i] * (half_dt / inertia);
  }
}

void NveSphere::initial_integrate(System& system) {
  const std::vector<char> frozen = frozen_flags(system);
  half_kick(system, frozen);
  // The prescribed velocity of each frozen species for this step.
  std::vector<Vec3> frozen_velocity(frozen.size());
  for (int k = 0; k < system.species.size(); ++k) {
    const Species& s = system.species[k];
    if (s.frozen && system.time >= s.move_start)
      frozen_velocity[static_cast<std::size_t>(k)] = s.move_velocity;
  }
  ParticleData& p = system.particles;
  const double dt = system.dt;
  const std::size_t n = p.n_local();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_frozen(frozen, p.species[i])) {
      p.v[i] = frozen_velocity[static_cast<std::size_t>(p.species[i])];
      p.omega[i] = {};
    }
    p.x[i] += p.v[i] * dt;
  }
}

void NveSphere::final_integrate(System& system, const ForceTally&) {
  half_kick(system, frozen_flags(system));
}

}  // namespace mesopart
