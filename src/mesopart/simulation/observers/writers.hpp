// The writers a run schedules, each an Observer with its own `every`: thermo CSV, extended-XYZ
// trajectory, LAMMPS text dump, DL_POLY HISTORY and binary checkpoint. File formats live in io/; these only
// open files (io/output_file), decide when, and keep appending across a resume.
#pragma once
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "mesopart/io/dlpoly_write.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/output_file.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

/// thermo CSV: step,time,temperature,kinetic_energy,potential_energy,total_energy,pressure,
/// pxx,pyy,pzz,density,particle_steps_per_second. The last is written with a fixed width
/// (%.3e), so the file's length, which checkpoints record, does not depend on the machine's
/// speed: a run and the same run resumed write checkpoints equal byte for byte.
class ThermoWriter final : public Observer {
 public:
  /// `bodies`: the system has rigid bodies; two columns more, the translational and the
  /// rotational temperature.
  ThermoWriter(std::string path, std::uint64_t every, bool append, bool bodies = false);
  std::string name() const override { return "thermo"; }
  bool needs_energy() const override { return true; }
  bool needs_virial() const override { return true; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }
  static std::string header(bool bodies = false);

 private:
  std::string path_;
  bool bodies_;
  OutputFile out_;
};

/// Extended-XYZ trajectory. The column layout is fixed when the run is built: `columns` (its
/// element symbols taken from the input's species, so a resumed run writes the same ones), or
/// default_extxyz_columns of each frame's System when not given.
class ExtxyzWriter final : public Observer {
 public:
  ExtxyzWriter(std::string path, std::uint64_t every, bool append,
               std::optional<ExtxyzColumns> columns = std::nullopt);
  std::string name() const override { return "extxyz"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }

 private:
  OutputFile out_;
  std::optional<ExtxyzColumns> columns_;
};

/// LAMMPS text dump; `omega`: with the omegax omegay omegaz columns (rigid bodies add them
/// anyway).
class LammpsDumpWriter final : public Observer {
 public:
  LammpsDumpWriter(std::string path, std::uint64_t every, bool append, bool omega = false);
  std::string name() const override { return "lammps_dump"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }

 private:
  OutputFile out_;
  bool omega_;
};

/// DL_POLY HISTORY (io/dlpoly_write): `keytrj` 0 positions, 1 and velocities, 2 and forces;
/// `names` fixed when the run is built, as the extxyz columns are. The header is written when
/// the file is created (the particle count and cell key of `system`); every frame must have
/// that particle count and cell key (Error otherwise: HISTORY cannot change them).
class DlpolyHistoryWriter final : public Observer {
 public:
  DlpolyHistoryWriter(std::string path, std::uint64_t every, bool append, const System& system,
                      DlpolyNames names, int keytrj);
  std::string name() const override { return "dlpoly_history"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }

 private:
  OutputFile out_;
  DlpolyNames names_;
  int keytrj_;
  std::size_t atoms_;
  int imcon_;
};

/// Writes the whole state atomically (temp file + rename) to `path`, replacing the last one;
/// `{step}` in the path is replaced by the step number to keep every checkpoint.
class CheckpointWriter final : public Observer {
 public:
  CheckpointWriter(std::string path, std::uint64_t every) : Observer(every), path_(std::move(path)) {}
  std::string name() const override { return "checkpoint"; }
  void observe(const Simulation& sim) override;
  std::vector<std::string> replaced_files() const override { return {path_}; }
  /// Writes a checkpoint of `sim` to `path` now (used on failure and at the end of a run).
  static void write(const Simulation& sim, const std::string& path);
  std::string path_for(std::uint64_t step) const;

 private:
  std::string path_;
};

}  // namespace mesopart
