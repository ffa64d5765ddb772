// Extended XYZ (extxyz) trajectories: a writer for the local particles of a System and a reader
// that turns frames written by us, ASE, OVITO or QUIP into plain arrays (Frame). Analysis code
// sees only Box + arrays, so Frame and the reader live here in io and analysis stays independent.
// Format: line 1 = N, line 2 = key=value pairs (Lattice, Origin, Properties, pbc, Time, Step).
#pragma once
#include <cstdint>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/particles/species.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// The optional columns of a written frame. default_extxyz_columns(system) gives the usual
/// ones; a run that turns its particles (granular spheres) sets `omega` too.
struct ExtxyzColumns {
  /// The species column's element symbol per species index (ASE reads symbols only); empty:
  /// species_elements(system.species). The species names go into species_name:S:1.
  std::vector<std::string> elements;
  bool omega = false;        ///< omega:R:3, ParticleData::omega (space frame)
  bool orientation = false;  ///< orientation:R:4, the quaternion as x y z w (OVITO's order)
  /// With `orientation`: one per local particle (hard cubes); empty: each rigid-body member's
  /// body orientation, identity (0 0 0 1) for a free particle.
  std::vector<Quat> orientations;
};

/// elements of system.species; omega and orientation when the system has rigid bodies.
ExtxyzColumns default_extxyz_columns(const System& system);

/// Writes one frame of the local particles (ghosts are skipped): columns
/// id:I:1 species:S:1 pos:R:3 velo:R:3 radius:R:1 mass:R:1 image:I:3, then body:I:1 (with
/// rigid bodies), omega:R:3 and orientation:R:4 (when `columns` asks) and species_name:S:1;
/// positions as stored (wrapped), every double in its shortest round-trip form. Species names
/// and elements must not contain whitespace or quotes (Error otherwise).
void write_extxyz_frame(std::ostream& out, const System& system, const ExtxyzColumns& columns);
/// The same with default_extxyz_columns(system).
void write_extxyz_frame(std::ostream& out, const System& system);

/// One frame as read from a file. Arrays of absent optional columns are left empty and their
/// has_* flag is false; `species` and `x` are always filled.
struct Frame {
  Box box;
  std::uint64_t step = 0;  ///< Step=, 0 when absent
  double time = 0.0;       ///< Time=, 0 when absent
  std::vector<std::int64_t> id;
  std::vector<std::string> species;
  std::vector<Vec3> x, v;
  std::vector<double> radius, mass;
  std::vector<Image> image;
  std::vector<Vec3> omega;    ///< angular velocity (omega:R:3)
  std::vector<Vec3> momenta;  ///< ASE's momenta:R:3, m v
  /// mesopart's body:I:1, the rigid body each sphere belongs to (-1: a free particle). Read for
  /// the body-level analyses of a trajectory (fibre networks); system_from_frame ignores it.
  std::vector<std::int64_t> body;
  bool has_velocity = false, has_radius = false, has_mass = false, has_image = false,
       has_id = false, has_omega = false, has_momenta = false, has_body = false;
  /// `species` holds the species_name column (mesopart's own files), not the species column
  /// (which then holds element symbols).
  bool has_species_name = false;
  /// Per-particle columns the reader recognised as none of the above, as named in the file
  /// (forces, charges, orientations, ...): checked but not kept.
  std::vector<std::string> other_columns;
  std::string where;  ///< "<file>:<line>" of the frame's comment line ("" when built in code)
};

/// Reads the frames of an extxyz file one by one. Columns may come in any order and of types
/// S/R/I/L; species (also named element/symbol/symbols/type/atom_types) and pos are required;
/// id, velo, radius, mass (or masses), image (or OVITO's map_shift), omega, momenta, body and
/// species_name are used when present; other columns are checked against their type, named in
/// Frame::other_columns and skipped. A missing pbc means
/// periodic; a missing Lattice is an error. Only orthorhombic lattices are accepted. Every
/// parse error is an Error whose where() is "<file>:<line>".
class ExtxyzReader {
 public:
  explicit ExtxyzReader(const std::string& path);
  /// Reads the next frame into `frame`; false at the end of the file.
  bool next(Frame& frame);

 private:
  bool read_line(std::string& line);
  std::string where() const;
  std::string where(std::size_t line) const;

  std::string path_;
  std::ifstream in_;
  std::size_t line_number_ = 0;  ///< lines read so far (1-based number of the last one)
};

/// Builds a System from a frame: box, step and time from the frame; species names looked up in
/// `species` (a name that is no species but the element of exactly one species, explicit or
/// derived, is that species; other unknown names are added with the Species defaults), which is
/// then copied into the System; mass and radius from the frame when present, else the species
/// defaults; velocities from velo, else momenta / mass (both given: they must agree), else 0;
/// omega from the frame when present, else 0; tags from id when present, else 0..N-1; image
/// counters kept. Positions outside the box on a periodic
/// axis are wrapped in with the crossings added to the image, so the unwrapped position holds.
System system_from_frame(const Frame& frame, SpeciesTable& species);

}  // namespace mesopart
