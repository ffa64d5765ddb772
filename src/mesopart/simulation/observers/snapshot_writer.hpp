// [output.dlpoly_config] and [output.lammps_data]: the state in another program's start format
// (DL_POLY's REVCON, LAMMPS's write_data), so a run can go on in DL_POLY or LAMMPS, or be read
// by the tools of those worlds (ASE, MDAnalysis). Written at the end of every run and, with
// `every`, also during it, each time replacing the last one atomically.
#pragma once
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "mesopart/simulation/observer.hpp"

namespace mesopart {

struct System;

class SnapshotWriter final : public Observer {
 public:
  /// `write` puts the whole file for `system` into the stream; `format` names it in errors.
  using Format = std::function<void(std::ostream&, const System&)>;
  SnapshotWriter(std::string format, std::string path, std::uint64_t every, Format write);
  std::string name() const override { return format_; }
  void observe(const Simulation& sim) override;
  /// The end of the run: written unless this step's sample was (every divides the last step).
  void complete(const Simulation& sim) override;
  std::vector<std::string> replaced_files() const override { return {path_}; }

 private:
  void write(const Simulation& sim);
  std::string format_, path_;
  Format write_;
  std::uint64_t written_step_ = UINT64_MAX;
};

}  // namespace mesopart
