// The writers a run schedules, each an Observer with its own `every`: thermo CSV, extended-XYZ
// trajectory, LAMMPS text dump and binary checkpoint. File formats live in io/; these only
// open files, decide when, and keep appending across a resume.
#pragma once
#include <fstream>
#include <memory>
#include <string>

#include "mesopart/simulation/observer.hpp"

namespace mesopart {

/// Opens `path` for writing, or for appending when `append` (a resumed run); throws a clear
/// Error if it cannot.
std::unique_ptr<std::ofstream> open_output(const std::string& path, bool append);

/// thermo CSV: step,time,temperature,kinetic_energy,potential_energy,total_energy,pressure,
/// pxx,pyy,pzz,density,particle_steps_per_second.
class ThermoWriter final : public Observer {
 public:
  ThermoWriter(std::string path, std::uint64_t every, bool append);
  std::string name() const override { return "thermo"; }
  bool needs_energy() const override { return true; }
  bool needs_virial() const override { return true; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_->flush(); }
  static std::string header();

 private:
  std::string path_;
  std::unique_ptr<std::ofstream> out_;
};

class ExtxyzWriter final : public Observer {
 public:
  ExtxyzWriter(std::string path, std::uint64_t every, bool append);
  std::string name() const override { return "extxyz"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_->flush(); }

 private:
  std::unique_ptr<std::ofstream> out_;
};

class LammpsDumpWriter final : public Observer {
 public:
  LammpsDumpWriter(std::string path, std::uint64_t every, bool append);
  std::string name() const override { return "lammps_dump"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_->flush(); }

 private:
  std::unique_ptr<std::ofstream> out_;
};

/// Writes the whole state atomically (temp file + rename) to `path`, replacing the last one;
/// `{step}` in the path is replaced by the step number to keep every checkpoint.
class CheckpointWriter final : public Observer {
 public:
  CheckpointWriter(std::string path, std::uint64_t every) : Observer(every), path_(std::move(path)) {}
  std::string name() const override { return "checkpoint"; }
  void observe(const Simulation& sim) override;
  /// Writes a checkpoint of `sim` to `path` now (used on failure and at the end of a run).
  static void write(const Simulation& sim, const std::string& path);
  std::string path_for(std::uint64_t step) const;

 private:
  std::string path_;
};

}  // namespace mesopart
