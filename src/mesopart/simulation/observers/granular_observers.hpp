// The DEM observers, each on its own schedule: wall forces and stresses (walls.csv), the forces
// on frozen species such as substrates with the gap and strain between two of them
// (substrates.csv: the stress-strain curve of a compaction), packing fraction / coordination /
// kinetic energy over time (granular.csv, with a coordination histogram per sample), and the
// contact-force network (contacts.csv: one row per contact, for visualisation).
#pragma once
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mesopart/analysis/coordination.hpp"
#include "mesopart/analysis/packing.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/simulation/observer.hpp"
#include "mesopart/simulation/observers/writers.hpp"

namespace mesopart {

class GranularPair;
class Walls;

/// walls.csv: step,time,wall,position,fx,fy,fz,normal_force,stress,contacts — one row per
/// wall (wall = its name). position = (current wall point) . n; F is the force ON the wall; normal_force =
/// -F . n (> 0 when the grains push on it); stress = normal_force / area (axis-aligned walls).
class WallWriter final : public Observer {
 public:
  WallWriter(std::string path, std::uint64_t every, bool append, const Walls& walls);
  std::string name() const override { return "walls"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }

 private:
  const Walls* walls_;
  OutputFile out_;
};

/// substrates.csv: step,time,species,z_mean,fx,fy,fz,stress_z,gap,strain — one row per frozen
/// species. F = the contact force on the species (the sum of its particles' forces minus
/// gravity's m g); stress_z = F_z / (L_x L_y). gap = z_mean(last frozen species) -
/// z_mean(first); strain = 1 - gap / gap0, where gap0 is the gap at the first sample at which
/// the last frozen species (the upper sheet) carries a contact force; 0 before that.
class SubstrateWriter final : public Observer {
 public:
  SubstrateWriter(std::string path, std::uint64_t every, bool append, std::vector<int> species,
                  Vec3 gravity);
  std::string name() const override { return "substrates"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

 private:
  std::vector<int> species_;
  Vec3 gravity_;
  OutputFile out_;
  std::optional<double> initial_gap_;
};

/// granular.csv: step,time,kinetic_energy,translational_ke,rotational_ke,packing_fraction,
/// mean_coordination,counted,contacts,mean_coordination_without_rattlers,rattlers — <Z> over
/// the counted particles (centres in the region, non-frozen; contacts with frozen particles
/// and walls not counted), then again with the rattlers left out: grains with fewer than
/// rattler_threshold contacts, removed iteratively, where contacts with frozen particles
/// (a substrate) and walls DO count, since they hold a grain up; and, when a histogram
/// file is given, the coordination histogram of all counted particles: step,time,z,count.
class GranularStatsWriter final : public Observer {
 public:
  /// `walls` (may be null): their contacts count as support in the rattler test.
  GranularStatsWriter(std::string path, std::string histogram_path, std::uint64_t every,
                      bool append, PackingOptions packing, CoordinationOptions coordination,
                      const Walls* walls);
  std::string name() const override { return "granular_stats"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<OutputFile*> appended_files() override;

 private:
  PackingOptions packing_;
  CoordinationOptions coordination_;
  const Walls* walls_;
  OutputFile out_, histogram_;
};

/// contacts.csv: step,time,tag_i,partner,px,py,pz,nx,ny,nz,overlap,fn,ftx,fty,ftz — every
/// sphere-sphere contact (partner = tag j) and wall contact (partner = -1 - wall index).
class ContactWriter final : public Observer {
 public:
  ContactWriter(std::string path, std::uint64_t every, bool append, const GranularPair* pair,
                const Walls* walls);
  std::string name() const override { return "contacts"; }
  bool needs_contact_forces() const override { return true; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }

 private:
  const GranularPair* pair_;
  const Walls* walls_;
  OutputFile out_;
};

/// Kinetic energy of translation and of rotation (I = 2/5 m r^2) of the non-frozen locals.
std::pair<double, double> granular_kinetic_energy(const Simulation& sim);

}  // namespace mesopart
