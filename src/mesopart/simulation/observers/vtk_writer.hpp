// [output.vtk]: frames for ParaView. Each sample is one VTK PolyData file of the particles
// (a vertex per particle with its radius, velocity, species, ... for ParaView's Glyph filter)
// and, for granular runs that ask, one of the contact network (a line per contact with its
// forces, for the Tube filter); a .pvd index per series lists the frames with their times.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/io/vtk_polydata.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

class GranularPair;
class Walls;
struct System;
struct ContactRecord;

/// The particles of `system` (owned ones, wrapped positions): point arrays id, species, radius,
/// mass, velocity, force, image, and omega (when `omega`), body and orientation (x y z w, as
/// in extxyz) with rigid bodies; field data TimeValue and Step.
VtkPolyData particle_polydata(const System& system, bool omega);

/// The contacts as line segments from each sphere's centre to its partner's (the image in
/// reach, across periodic boundaries), or to the contact point on a wall: line arrays
/// tag_i, partner (tag j, or -1 - wall index), normal_force, tangential_force, overlap,
/// sliding.
VtkPolyData contact_polydata(const System& system, const std::vector<ContactRecord>& contacts);

/// Writes `<stem>/<name>_<step>.vtp` per sample and rewrites `<stem>.pvd` (and, with contacts,
/// `<stem>/<name>_contacts_<step>.vtp` and `<stem>_contacts.pvd`), every file atomically, the
/// frame before its index: a crash leaves an index of whole frames. On a resume, the frames a
/// killed run wrote after its checkpoint are dropped from the index and removed.
class VtkWriter final : public Observer {
 public:
  VtkWriter(std::string pvd_path, std::uint64_t every, bool append, bool omega,
            const GranularPair* contacts_pair = nullptr, const Walls* contacts_walls = nullptr);
  std::string name() const override { return "vtk"; }
  bool needs_contact_forces() const override { return contacts_; }
  void begin(const Simulation& sim) override;
  void observe(const Simulation& sim) override;
  std::vector<std::string> replaced_files() const override;

 private:
  struct Series {
    std::string pvd;       ///< the index file
    std::string pattern;   ///< the frames, "{step}" for the step number
    std::vector<PvdEntry> entries;
  };
  void append_frame(Series& series, const Simulation& sim, const VtkPolyData& data);

  bool append_, omega_, contacts_;
  const GranularPair* pair_;
  const Walls* walls_;
  std::string frames_dir_;
  Series particles_, contact_series_;
};

}  // namespace mesopart
