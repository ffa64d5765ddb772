#include "mesopart/particles/particle_data.hpp"

#include <algorithm>

#include "mesopart/core/error.hpp"

namespace mesopart {

std::size_t ParticleData::add(const Vec3& position, const Vec3& velocity, double particle_mass,
                              double particle_radius, int particle_species,
                              std::int64_t particle_tag) {
  if (n_ghost() != 0) throw Error("cannot add a particle while ghosts exist", "ParticleData");
  x.push_back(position);
  v.push_back(velocity);
  f.push_back({});
  omega.push_back({});
  torque.push_back({});
  mass.push_back(particle_mass);
  radius.push_back(particle_radius);
  species.push_back(particle_species);
  tag.push_back(particle_tag);
  image.push_back({0, 0, 0});
  body.push_back(-1);
  ++layout_version_;
  return n_local_++;
}

void ParticleData::clear_ghosts() {
  const std::size_t n = n_local_;
  x.resize(n);
  v.resize(n);
  f.resize(n);
  omega.resize(n);
  torque.resize(n);
  mass.resize(n);
  radius.resize(n);
  species.resize(n);
  tag.resize(n);
  image.resize(n);
  body.resize(n);
  ghost_source.clear();
  ghost_shift.clear();
}

void ParticleData::reserve_ghosts(std::size_t ghosts) {
  const std::size_t n = n_total() + ghosts;
  x.reserve(n);
  v.reserve(n);
  f.reserve(n);
  omega.reserve(n);
  torque.reserve(n);
  mass.reserve(n);
  radius.reserve(n);
  species.reserve(n);
  tag.reserve(n);
  image.reserve(n);
  body.reserve(n);
  ghost_source.reserve(ghost_source.size() + ghosts);
  ghost_shift.reserve(ghost_shift.size() + ghosts);
}

void ParticleData::add_ghost(std::uint32_t source, const GhostShift& shift, const Box& box) {
  const Vec3 l = box.lengths();
  x.push_back(x[source] + Vec3{shift[0] * l.x, shift[1] * l.y, shift[2] * l.z});
  v.push_back(v[source]);
  f.push_back({});
  omega.push_back(omega[source]);
  torque.push_back({});
  mass.push_back(mass[source]);
  radius.push_back(radius[source]);
  species.push_back(species[source]);
  tag.push_back(tag[source]);
  image.push_back(image[source]);
  body.push_back(body[source]);
  ghost_source.push_back(source);
  ghost_shift.push_back(shift);
}

namespace {
template <class T>
void apply_order(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}
}  // namespace

void ParticleData::permute_local(const std::vector<std::uint32_t>& order) {
  if (n_ghost() != 0) throw Error("cannot reorder particles while ghosts exist", "ParticleData");
  if (order.size() != n_local_) throw Error("reorder permutation has the wrong size", "ParticleData");
  apply_order(x, order);
  apply_order(v, order);
  apply_order(f, order);
  apply_order(omega, order);
  apply_order(torque, order);
  apply_order(mass, order);
  apply_order(radius, order);
  apply_order(species, order);
  apply_order(tag, order);
  apply_order(image, order);
  apply_order(body, order);
  ++layout_version_;
}

std::int64_t ParticleData::next_tag() const {
  std::int64_t t = 0;
  for (std::size_t i = 0; i < n_local_; ++i) t = std::max(t, tag[i] + 1);
  return t;
}

void ParticleData::zero_forces() {
  std::fill(f.begin(), f.end(), Vec3{});
  std::fill(torque.begin(), torque.end(), Vec3{});
}

}  // namespace mesopart
