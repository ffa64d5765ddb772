// On-the-fly analyses as Observers: RdfObserver and MsdObserver feed the analysis layer's
// accumulators from the live System on their own schedule, write their CSV when the run
// finishes, and carry their sums through checkpoints so a resumed run gives the same result.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "mesopart/analysis/rdf.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

/// g(r) of the local particles every `every` steps from step `start` on; written to `path`
/// (columns as RdfAccumulator::table) in finish().
class RdfObserver final : public Observer {
 public:
  RdfObserver(std::string path, std::uint64_t every, std::uint64_t start, double r_max, int n_bins,
              std::vector<std::string> species_names);
  std::string name() const override { return "rdf"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<std::string> replaced_files() const override { return {path_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  const RdfAccumulator& accumulator() const { return rdf_; }
  std::uint64_t start() const { return start_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::uint64_t start_;
  RdfAccumulator rdf_;
  /// The step of the last frame added (a step observed twice, e.g. by two run() calls, is
  /// counted once); -1 before the first.
  std::int64_t last_step_ = -1;
};

/// The time window of a diffusion fit MSD = 6 D t + c (times in simulation units).
struct MsdFitWindow {
  double t_min = 0.0, t_max = 0.0;
};

/// MSD of the unwrapped positions (Box::unwrap with the image counters) every `every` steps,
/// one time origin (the first observed step). finish() writes the MSD to `path` and, when a
/// fit window is set, D to `fit_path` (columns diffusion,diffusion_error,intercept,n_points,
/// t_min,t_max). A fit that cannot be made (too few points in the window) does not throw from
/// finish(), which also runs while an error unwinds: it is reported by fit_error().
class MsdObserver final : public Observer {
 public:
  MsdObserver(std::string path, std::uint64_t every, std::optional<MsdFitWindow> fit = {},
              std::string fit_path = {});
  std::string name() const override { return "msd"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<std::string> replaced_files() const override { return {path_, fit_path_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  const MsdAccumulator& accumulator() const { return msd_; }
  /// The fit made by the last finish(), if any.
  const std::optional<DiffusionFit>& fit() const { return fit_result_; }
  /// Why the last finish() could not fit (empty when it could or no window was set).
  const std::string& fit_error() const { return fit_error_; }
  const std::string& path() const { return path_; }
  const std::string& fit_path() const { return fit_path_; }

 private:
  std::string path_;
  std::optional<MsdFitWindow> fit_window_;
  std::string fit_path_;
  MsdAccumulator msd_;
  std::int64_t last_step_ = -1;  ///< as in RdfObserver
  std::optional<DiffusionFit> fit_result_;
  std::string fit_error_;
};

}  // namespace mesopart
