// Kinetic sums over the local particles: kinetic energy, kinetic tensor, momentum, mass and
// temperature. All use block_sum, so each result is bit-identical for any OpenMP thread count
// (for a fixed array order). Ghosts are never counted. Units: kB = 1, so temperature is kT.
#pragma once
#include "mesopart/core/mat3.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// Translational kinetic energy, sum 0.5 m v^2 over the locals.
double kinetic_energy(const ParticleData& p);
/// Kinetic tensor sum m v v^T over the locals (twice the kinetic-energy tensor; its trace is 2 KE).
Mat3 kinetic_tensor(const ParticleData& p);
/// Total momentum sum m v over the locals.
Vec3 total_momentum(const ParticleData& p);
/// Total mass of the locals.
double total_mass(const ParticleData& p);
/// Centre-of-mass velocity P / M of the locals (zero when there is no mass).
Vec3 centre_of_mass_velocity(const ParticleData& p);
/// Degrees of freedom that carry temperature: 3 N_local - constrained_dof, floored at 0.
long translational_dof(const ParticleData& p, int constrained_dof);
/// Kinetic temperature 2 KE / (3 N - constrained_dof); 0 when no degree of freedom is left
/// (e.g. a single particle with its momentum fixed).
double temperature(const ParticleData& p, int constrained_dof);

}  // namespace mesopart
