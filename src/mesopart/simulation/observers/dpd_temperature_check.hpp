// DpdTemperatureCheck: in a DPD run the pair forces are the thermostat, and a time step that is
// too large shows up as a mean temperature away from the thermostat's kT (Groot & Warren 1997).
// This observer samples T during the run and, when the run ends, turns a drift of more than 5%
// into a warning with a suggested dt. The library prints nothing: the CLI prints warnings().
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/simulation/observer.hpp"

namespace mesopart {

class DpdTemperatureCheck final : public Observer {
 public:
  /// Relative drift of the mean T from kT beyond which finish() warns.
  static constexpr double kTolerance = 0.05;
  /// The suggested dt aims at this relative drift (the drift grows about as dt^2).
  static constexpr double kTargetDrift = 0.02;
  /// Fewer samples than this in the measured half of the run give no verdict.
  static constexpr std::size_t kMinSamples = 10;

  /// target_kT > 0: the DPD thermostat temperature; samples T every `every` steps.
  DpdTemperatureCheck(double target_kT, std::uint64_t every);
  std::string name() const override { return "dpd_temperature_check"; }
  void observe(const Simulation& sim) override;
  /// Averages the second half of the samples (the first half lets T relax from the start),
  /// with a block-average standard error, and records a warning when the mean is off kT by
  /// more than kTolerance and by more than 3 standard errors: "the run is too short" when T
  /// is still moving towards kT over that half, else "dt is too large" with a suggested dt.
  void finish(const Simulation& sim) override;
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  /// The warnings of the last finish() (none or one line).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Mean T and its standard error over the measured half of the run (after finish()).
  double mean_temperature() const { return mean_; }
  double standard_error() const { return standard_error_; }
  double target_kT() const { return target_kT_; }

 private:
  double target_kT_;
  std::vector<double> samples_;
  std::vector<std::uint64_t> sample_steps_;
  double mean_ = 0.0, standard_error_ = 0.0;
  std::vector<std::string> warnings_;
};

}  // namespace mesopart
