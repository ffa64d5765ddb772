// [output.h5md]: the trajectory as an H5MD 1.1 file (HDF5; docs/outputs.md has the layout).
// The particles go in tag order, whatever order the spatial sort keeps them in memory, so the
// per-particle arrays index the same particle in every frame and id, species, mass and radius
// (fixed for a particle in a step-based run) are time-independent elements. Position, image,
// velocity, force, omega, orientation and the box are time-dependent elements sharing the
// position's step and time (hard links, as H5MD asks of image and box), as are the observables
// (the thermo quantities at the same steps, which MDAnalysis reads frame by frame).
// A frame is flushed as soon as it is written, so a killed run leaves a file of whole frames;
// checkpoints record the number of frames (FrameOutput), and a resume cuts every element back
// to it before appending: a resumed run's datasets equal those of an uninterrupted one.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mesopart/io/h5md_file.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

struct System;

struct H5mdOptions {
  std::string path;
  std::uint64_t every = 1000;
  bool velocity = true;
  bool force = false;
  int compression = 0;  ///< deflate level of the per-particle elements, 0: none
  std::string author = "unknown";
  std::string email;
};

class H5mdWriter final : public Observer, public FrameOutput {
 public:
  /// `omega`: the particles turn (an omega element); rigid bodies add orientation and body.
  /// `append`: a resumed run, which appends to the file it finds. Checks now that the path can
  /// be written (Error otherwise); the file itself is created when the run begins.
  H5mdWriter(H5mdOptions options, bool append, bool omega);
  std::string name() const override { return "h5md"; }
  bool needs_energy() const override { return true; }
  bool needs_virial() const override { return true; }
  void begin(const Simulation& sim) override;
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<FrameOutput*> appended_frame_outputs() override { return {this}; }

  const std::string& path() const override { return options_.path; }
  std::uint64_t sync() override;
  void resume_at(std::uint64_t frames, const std::string& source) override;

 private:
  /// Creates the file with its metadata and fixed elements, or opens the one of the run being
  /// resumed; then declares every series.
  void open_file(const System& system);
  void declare_series(const System& system);

  H5mdOptions options_;
  bool append_, omega_;
  std::optional<std::uint64_t> resume_frames_;  ///< set by resume_at
  std::optional<H5mdFile> file_;
  std::uint64_t frames_ = 0;
  struct Series {
    std::size_t position, image, edges, offset;
    std::optional<std::size_t> velocity, force, omega, orientation;
    std::size_t temperature, kinetic_energy, potential_energy, total_energy, pressure,
        pressure_tensor, number_density;
    std::optional<std::size_t> temperature_translational, temperature_rotational;
  } series_{};
};

}  // namespace mesopart
