// Initial velocities drawn from the Maxwell-Boltzmann distribution at temperature kT. Each
// particle's draw is keyed by its tag (not its array index), and the sums are taken in tag
// order, so the result is bit-identical whatever the array order or thread count.
#pragma once
#include <cstdint>

#include "mesopart/particles/particle_data.hpp"

namespace mesopart {

/// Sets the velocities of the locals: v_i = sqrt(kT / m_i) * (three standard normals from
/// CounterRng(seed, StreamId::initial_velocities, 0, tag_i)), then removes the centre-of-mass
/// velocity and rescales so that temperature(p, constrained_dof) == kT (to round-off).
/// kT = 0 gives all-zero velocities. Throws for kT < 0, a non-positive mass, or when no
/// thermal degree of freedom is left (e.g. one particle with its momentum removed).
/// Ghost velocities are not touched (the Comm copies them from their sources).
void assign_maxwell_boltzmann(ParticleData& p, double kT, std::uint64_t seed, int constrained_dof);

}  // namespace mesopart
