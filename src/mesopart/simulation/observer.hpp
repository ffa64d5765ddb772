// Observer: something that looks at the run on its own schedule — a writer (thermo, trajectory,
// checkpoint) or an on-the-fly analysis. `every` steps, counted from step 0; 0 = never.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/core/bytes.hpp"

namespace mesopart {

class Simulation;
class OutputFile;

/// An output that grows by whole frames rather than bytes (an HDF5 file: [output.h5md]). It
/// takes part in checkpoints as an OutputFile does, with a count of frames for a length: each
/// checkpoint records it, and a resume cuts the file back to it (simulation/output_lengths).
class FrameOutput {
 public:
  virtual ~FrameOutput() = default;
  virtual const std::string& path() const = 0;
  /// Puts the frames written so far on the disk and returns their number.
  virtual std::uint64_t sync() = 0;
  /// A resumed run's file held `frames` frames at the checkpoint `source`: the file is cut back
  /// to them before the first frame is appended.
  virtual void resume_at(std::uint64_t frames, const std::string& source) = 0;
};

class Observer {
 public:
  explicit Observer(std::uint64_t every) : every_(every) {}
  virtual ~Observer() = default;
  virtual std::string name() const = 0;
  std::uint64_t every() const { return every_; }
  bool due(std::uint64_t step) const { return every_ > 0 && step % every_ == 0; }
  /// Whether `observe` needs the potential energy / the virial of the current step.
  virtual bool needs_energy() const { return false; }
  virtual bool needs_virial() const { return false; }
  /// Reads the per-contact forces of granular contacts (ForceFlags::contact_forces).
  virtual bool needs_contact_forces() const { return false; }
  /// Called once before the first step of a run (or of a resumed run).
  virtual void begin(const Simulation&) {}
  virtual void observe(const Simulation& sim) = 0;
  /// Called when the run ends normally, its steps done or stopped by a signal (not after an
  /// error), before finish: for what is written of the last state only.
  virtual void complete(const Simulation&) {}
  /// Called when the run ends (normally or by an error): flush and close.
  virtual void finish(const Simulation&) {}
  virtual void save_state(ByteWriter&) const {}
  virtual void load_state(ByteReader&) {}
  /// The files it appends to as the run goes. Every checkpoint puts them on the disk and
  /// records their lengths; a resume cuts them back to those (simulation/output_lengths).
  virtual std::vector<OutputFile*> appended_files() { return {}; }
  /// The same for outputs counted in frames.
  virtual std::vector<FrameOutput*> appended_frame_outputs() { return {}; }
  /// The files it rewrites whole through io/atomic_file (a pattern may hold "{step}"): a new
  /// run removes the temp files a killed rewrite of them left behind.
  virtual std::vector<std::string> replaced_files() const { return {}; }

 private:
  std::uint64_t every_;
};

}  // namespace mesopart
