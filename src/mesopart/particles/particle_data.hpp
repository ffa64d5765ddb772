// ParticleData: the particles as a structure of arrays. Indices [0, n_local) are owned;
// [n_local, n_total) are ghosts (periodic images now, other ranks' particles once MPI
// arrives). Every array holds n_total entries so that pair loops read ghosts like locals.
// A particle keeps its permanent `tag` while its array index changes (spatial sorting).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"

namespace mesopart {

using GhostShift = std::array<std::int8_t, 3>;

struct ParticleData {
  // Per-particle state, n_total entries each.
  std::vector<Vec3> x;       ///< position (wrapped into the box at neighbour-list builds)
  std::vector<Vec3> v;       ///< velocity
  std::vector<Vec3> f;       ///< force (sum of all interactions this step)
  std::vector<Vec3> omega;   ///< angular velocity (granular spheres)
  std::vector<Vec3> torque;  ///< torque
  std::vector<double> mass;
  std::vector<double> radius;
  std::vector<int> species;
  std::vector<std::int64_t> tag;
  std::vector<Image> image;  ///< periodic crossings: unwrapped = x + image * L
  /// Rigid body the particle belongs to (index into System::bodies), -1 for a free particle.
  /// Constituents of one body are never listed as neighbours of each other.
  std::vector<std::int32_t> body;

  // Ghost bookkeeping, one entry per ghost: the local particle it copies and the box
  // multiples it is shifted by. Ghost positions are always x[source] + shift * L, so they
  // follow box changes.
  std::vector<std::uint32_t> ghost_source;
  std::vector<GhostShift> ghost_shift;

  std::size_t n_local() const { return n_local_; }
  std::size_t n_ghost() const { return x.size() - n_local_; }
  std::size_t n_total() const { return x.size(); }

  /// Appends a local particle (only while there are no ghosts). Returns its index.
  std::size_t add(const Vec3& position, const Vec3& velocity, double particle_mass,
                  double particle_radius, int particle_species, std::int64_t particle_tag);
  /// Removes all ghosts (arrays shrink to n_local).
  void clear_ghosts();
  /// Appends a ghost copy of local particle `source` shifted by `shift` box lengths.
  void add_ghost(std::uint32_t source, const GhostShift& shift, const Box& box);
  /// Room for `ghosts` ghosts in every array, so adding them does not grow the arrays by
  /// doubling (after a spatial sort they hold exactly the locals, and doubling them would
  /// about double the particle arrays' memory).
  void reserve_ghosts(std::size_t ghosts);
  /// Reorders the local particles: new index k holds old index order[k]. No ghosts allowed.
  void permute_local(const std::vector<std::uint32_t>& order);
  /// Largest tag + 1 (the next free tag).
  std::int64_t next_tag() const;
  /// Zeroes force and torque of locals and ghosts.
  void zero_forces();
  /// Bumped whenever the locals' order or count changes (add, permute_local): caches of
  /// particle indices (rigid-body member indices) compare it to know they are still valid.
  std::uint64_t layout_version() const { return layout_version_; }

 private:
  std::size_t n_local_ = 0;
  std::uint64_t layout_version_ = 0;
};

}  // namespace mesopart
