// Body-level analyses as Observers (issue 5): g(r) of body centres of mass in units of a body
// length, the MSD of the unwrapped centres of mass with an Einstein fit, and a time series of
// nematic S2, cubatic P4 and the orientation autocorrelation. Each feeds an analysis-layer
// accumulator from System::bodies and carries its state through checkpoints.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "mesopart/analysis/rdf.hpp"
#include "mesopart/core/quaternion.hpp"
#include "mesopart/particles/body_data.hpp"
#include "mesopart/simulation/observer.hpp"
#include "mesopart/simulation/observers/analysis_observers.hpp"
#include "mesopart/simulation/observers/writers.hpp"

namespace mesopart {

/// The body types an analysis looks at, by name, resolved against `bodies` to type indices in
/// the order given (empty = every type that has bodies, lowest index first). Throws Error when
/// there are no bodies, when a name is not a body type (listing those there are), when a name is
/// repeated, or when no body has any of the types.
std::vector<int> resolve_body_types(const BodyData& bodies, const std::vector<std::string>& names,
                                    const std::string& where);

/// Indices of the bodies whose type is in `types`, in body order.
std::vector<std::size_t> bodies_of_types(const BodyData& bodies, const std::vector<int>& types);

struct BodyRdfSettings {
  std::uint64_t every = 100;
  std::uint64_t start = 0;  ///< first step sampled
  /// Largest distance, in units of `length` (the CSV's r column); r_max * length may be at most
  /// half the shortest periodic box length.
  double r_max = 0.0;
  int bins = 200;
  std::vector<std::string> types;  ///< body types whose centres are counted; empty = all
  /// The unit of distance; unset = type_length of the first selected type (cube edge, rod
  /// length, sphere diameter).
  std::optional<double> length;
};

/// g(r) of the centres of mass of the selected bodies (folded into the box; bodies count as
/// points, one species per selected type) every `every` steps from `start` on. finish() writes
/// the CSV: r_over_length, g, n (the mean number of selected centres within r of one), and when
/// more than one type is selected g_<A>_<B> (A <= B in the order given) and n_<A>_<B> (B around
/// A) per type pair.
class BodyRdfObserver final : public Observer {
 public:
  BodyRdfObserver(std::string path, const BodyData& bodies, BodyRdfSettings settings);
  std::string name() const override { return "body_rdf"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<std::string> replaced_files() const override { return {path_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  /// Distances inside are in simulation units; r() / length() gives the CSV's first column.
  const RdfAccumulator& accumulator() const { return rdf_; }
  double length() const { return length_; }
  const std::vector<int>& types() const { return types_; }
  CsvTable table() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::uint64_t start_;
  std::vector<int> types_;
  std::vector<int> species_of_type_;  ///< body type -> accumulator species (-1: not selected)
  double length_;
  RdfAccumulator rdf_;
  std::int64_t last_step_ = -1;  ///< as in RdfObserver
};

struct BodyMsdSettings {
  std::uint64_t every = 100;
  /// The time origin is the first step observed at or after `start`.
  std::uint64_t start = 0;
  std::vector<std::string> types;  ///< empty = all
  /// Subtract the mean displacement of the selected bodies (a drift of the whole system).
  bool remove_drift = true;
  std::optional<MsdFitWindow> fit;  ///< lag window of MSD = 6 D t + c (simulation time units)
  std::string fit_path;             ///< where the fit goes (needed with `fit`)
};

/// MSD of the unwrapped centres of mass (BodyData::com) of the selected bodies, one time
/// origin, matched by body index. finish() writes the MSD (columns as MsdAccumulator::table:
/// lag,msd,msd_x,msd_y,msd_z,n_origins) and, with a fit window, the fit (columns as MsdObserver:
/// diffusion,diffusion_error,intercept,n_points,t_min,t_max); a fit that cannot be made is
/// reported by fit_error(), not thrown, as in MsdObserver.
class BodyMsdObserver final : public Observer {
 public:
  BodyMsdObserver(std::string path, const BodyData& bodies, BodyMsdSettings settings);
  std::string name() const override { return "body_msd"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override;
  std::vector<std::string> replaced_files() const override {
    return {path_, settings_.fit_path};
  }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  const MsdAccumulator& accumulator() const { return msd_; }
  const std::optional<DiffusionFit>& fit() const { return fit_result_; }
  const std::string& fit_error() const { return fit_error_; }
  const std::string& path() const { return path_; }
  const std::string& fit_path() const { return settings_.fit_path; }

 private:
  std::string path_;
  BodyMsdSettings settings_;
  std::vector<int> types_;
  MsdAccumulator msd_;
  std::int64_t last_step_ = -1;
  std::optional<DiffusionFit> fit_result_;
  std::string fit_error_;
};

struct OrderSettings {
  std::uint64_t every = 100;
  std::uint64_t start = 0;  ///< the reference of the autocorrelation is the first step observed
  std::vector<std::string> types;  ///< empty = all
  int axis = 2;  ///< body axis for S2 and the autocorrelation: 0 = x, 1 = y, 2 = z (rod axis)
};

/// One CSV row per observed step, columns
///   step,time,s2,director_x,director_y,director_z,p4,acf_p1,acf_p2:
/// nematic S2 and director of body axis `axis`, cubatic P4 of the three body axes, and
/// acf_pl = (1/N) sum_i P_l(u_i(t0) . u_i(t)) with u = body axis `axis` and t0 the first observed
/// step (acf_p1 = <cos theta>, acf_p2 = <(3 cos^2 theta - 1)/2>; both 1 at t0). The reference
/// orientations are checkpointed, so a resumed run continues the same columns.
class OrderObserver final : public Observer {
 public:
  OrderObserver(std::string path, bool append, const BodyData& bodies, OrderSettings settings);
  std::string name() const override { return "order"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

  static std::string header();
  /// The orientations the autocorrelation is measured from (empty before the first row).
  const std::vector<Quat>& reference() const { return reference_; }
  std::int64_t reference_step() const { return reference_step_; }

 private:
  std::uint64_t start_;
  int axis_;
  std::vector<int> types_;
  OutputFile out_;
  std::vector<Quat> reference_;
  std::int64_t reference_step_ = -1;
  std::int64_t last_step_ = -1;
};

}  // namespace mesopart
