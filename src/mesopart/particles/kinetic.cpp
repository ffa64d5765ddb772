#include "mesopart/particles/kinetic.hpp"

#include "mesopart/core/deterministic_sum.hpp"

namespace mesopart {

double kinetic_energy(const ParticleData& p) {
  return 0.5 *
         block_sum<double>(p.n_local(), [&](std::size_t i) { return p.mass[i] * norm2(p.v[i]); });
}

Mat3 kinetic_tensor(const ParticleData& p) {
  return block_sum<Mat3>(p.n_local(), [&](std::size_t i) {
    Mat3 t;
    t.add_outer(p.mass[i] * p.v[i], p.v[i]);
    return t;
  });
}

Vec3 total_momentum(const ParticleData& p) {
  return block_sum<Vec3>(p.n_local(), [&](std::size_t i) { return p.mass[i] * p.v[i]; });
}

double total_mass(const ParticleData& p) {
  return block_sum<double>(p.n_local(), [&](std::size_t i) { return p.mass[i]; });
}

Vec3 centre_of_mass_velocity(const ParticleData& p) {
  const double m = total_mass(p);
  return m > 0.0 ? total_momentum(p) / m : Vec3{};
}

long translational_dof(const ParticleData& p, int constrained_dof) {
  const long dof = 3 * static_cast<long>(p.n_local()) - constrained_dof;
  return dof > 0 ? dof : 0;
}

double temperature(const ParticleData& p, int constrained_dof) {
  const long dof = translational_dof(p, constrained_dof);
  if (dof == 0) return 0.0;
  return 2.0 * kinetic_energy(p) / static_cast<double>(dof);
}

}  // namespace mesopart
