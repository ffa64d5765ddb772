// Walls ("walls"): flat planes with their own granular material, fixed or moving at a constant
// velocity, that spheres touch through the same contact laws as sphere-sphere contacts
// (contact_model.hpp), with a wall as a partner of infinite radius and mass. Also the force on
// each wall (for pressure or compaction control) and a start-up check of the geometry.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/interaction.hpp"

namespace mesopart {

/// One plane. Particles live on the side `normal` points to; the plane moves as
/// point + velocity * max(0, t - start_time) (from system.time, so it is exact on resume).
struct WallSpec {
  std::string name;  ///< names the wall in errors and outputs (empty: "wall_<index>")
  Vec3 point;        ///< a point of the plane at t <= start_time
  Vec3 normal;       ///< into the particles' side; any length > 0 (normalised on construction)
  Vec3 velocity{};   ///< constant velocity from start_time on
  double start_time = 0.0;
  GranularMaterial material;
};

/// Contact of sphere i with wall k, where h = (x_i - p_k(t)).n_k is the centre's height:
///   delta = r_i - h > 0, n = n_k, R* = r_i, m* = m_i, E* etc. from combine_materials(particle
///   species material, wall material), contact point c = x_i - (r_i - delta/2) n, relative
///   velocity (v_i + omega_i x (c - x_i)) - v_wall(t); force F = contact_force(...) and torque
///   (c - x_i) x F on the sphere, -F on the wall.
/// Spheres of a frozen species do not touch walls. Only locals are visited (cutoff() is 0: no
/// neighbour list needed). The wall forces are external: they add NO virial (the pressure
/// from the virial is that of the particles among themselves; read the wall load from
/// wall_forces()). With flags.energy the elastic energy of the wall contacts is added:
/// hooke (1/2) k_n delta^2, hertz/hkk (8/15) E* sqrt(R*) delta^(5/2).
/// The tangential history is kept per (wall, particle tag): it survives spatial sorting,
/// insertion and deletion of other particles, and save_state/load_state; it is reset when the
/// contact opens. Every result is bit-identical for any number of OpenMP threads.
/// Note: each compute() advances the tangential springs by one step (xi += v_t dt); call it
/// once per time step.
class Walls final : public Interaction {
 public:
  /// species_materials[s]: the material of species s; frozen_species[s]: species s is frozen
  /// (empty: none is). Throws Error (where "wall.<name>" for a wall, "walls.species[<s>]" for
  /// a species material, "walls.contact" for the settings) for invalid values: a zero or
  /// non-finite normal, non-finite point/velocity/start_time, duplicate names, bad materials.
  Walls(ContactSettings settings, std::vector<GranularMaterial> species_materials,
        std::vector<bool> frozen_species, std::vector<WallSpec> walls);

  std::string name() const override { return "walls"; }
  double cutoff(int, int) const override { return 0.0; }
  /// Adds wall contact forces and torques to the locals (and the elastic energy). Throws
  /// Error naming the step if two opposing walls have come to cross, and for a particle whose
  /// species has no material.
  void compute(System& system, const NeighborList& list, const ForceFlags& flags,
               ForceTally& tally) override;
  /// History sorted by (tag, wall), last wall forces and contact records: resumes bit for bit.
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  std::size_t n_walls() const { return walls_.size(); }
  /// The walls as given (normals normalised, empty names filled in).
  const std::vector<WallSpec>& specs() const { return walls_; }
  /// Index of the wall called `name`, or -1.
  int find_wall(const std::string& name) const;
  /// Where wall k's reference point is at `time`.
  Vec3 wall_point(std::size_t k, double time) const;
  /// Wall k's velocity at `time` (0 before its start_time).
  Vec3 wall_velocity(std::size_t k, double time) const;
  /// Area of an axis-aligned wall inside `box`: the product of the box lengths along the two
  /// axes across its normal. Throws Error for a wall that is not axis-aligned.
  double wall_area(std::size_t k, const Box& box) const;

  /// Force ON each wall from the last compute(): minus the sum of its contact forces, summed
  /// in fixed blocks of the particles' array order: identical for any thread count and after
  /// a resume; after a spatial sort it may differ in the last bit (a particle's own force
  /// never does: it sums its walls in wall order).
  const std::vector<Vec3>& wall_forces() const { return wall_forces_; }
  /// Number of spheres touching each wall at the last compute().
  const std::vector<std::size_t>& contact_counts() const { return contact_counts_; }
  /// The contacts of the last compute(), sorted by (tag, wall); partner = -1 - wall index.
  std::vector<ContactRecord> contacts(const System& system) const;

  /// Start-up check at system.time: throws Error naming the particle tag and the wall when a
  /// (non-frozen) particle's centre is on the wrong side of a wall or it overlaps a wall by
  /// more than 1% of its radius, and naming both walls when two parallel, opposing walls
  /// (n_a . n_b < -0.999) cross or leave less than the largest particle diameter between them.
  void check(const System& system) const;
  /// Simulation::setup's hook: runs check().
  void check_setup(const System& system, std::vector<std::string>& /*notes*/) const override {
    check(system);
  }

  const ContactSettings& settings() const { return settings_; }

 private:
  /// One sphere-wall contact of the last compute().
  struct Contact {
    std::uint32_t local = 0;  ///< local index at the last compute (UINT32_MAX after a load)
    std::uint32_t wall = 0;
    std::int64_t tag = 0;
    Vec3 xi;  ///< tangential spring elongation
    Vec3 point;
    double overlap = 0.0;
    double f_n = 0.0;
    Vec3 f_t;
    Vec3 v_t;  ///< the tangential relative velocity the law used
    bool sliding = false;
  };
  /// Contacts of the locals [b B, (b + 1) B) for B = kSumBlock, sorted by (local, wall).
  using Block = std::vector<Contact>;

  /// Makes the history's local indices match the particles' current order (remaps by tag
  /// when particles were sorted, added or removed since the last compute).
  void align_history(const ParticleData& p);
  /// Gap between opposing walls a and b at `time`: (p_b - p_a) . n_a.
  double gap(std::size_t a, std::size_t b, double time) const;
  bool frozen(int species) const {
    return static_cast<std::size_t>(species) < frozen_.size() &&
           frozen_[static_cast<std::size_t>(species)] != 0;
  }
  /// Throws Error for a species index without a material.
  void check_species(std::int64_t tag, int species) const;

  ContactSettings settings_;
  std::vector<GranularMaterial> species_materials_;
  std::vector<char> frozen_;
  std::vector<WallSpec> walls_;
  std::vector<ContactPairConstants> constants_;                ///< [species * n_walls + wall]
  std::vector<LawConstants> laws_;                             ///< law_constants() of constants_
  std::vector<std::pair<std::size_t, std::size_t>> opposing_;  ///< parallel, opposing walls

  std::vector<Block> history_, scratch_;
  std::vector<Vec3> wall_forces_;
  std::vector<std::size_t> contact_counts_;
};

}  // namespace mesopart
