// EventDrivenSimulation: the sibling of Simulation for exact event-driven MD — hard spheres
// (events/hard_sphere_md) or hard cubes (events/hard_polyhedron_md) — run on a schedule of
// fixed TIME intervals: it samples temperature, collision pressure and packing fraction into a
// thermo CSV, and feeds the shared analyses (centre RDF, MSD with an Einstein fit, cubatic
// order) and the extxyz writer, so a hard-body run gives the same files as a soft one.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesopart/analysis/msd.hpp"
#include "mesopart/analysis/rdf.hpp"
#include "mesopart/events/hard_polyhedron_md.hpp"
#include "mesopart/events/hard_sphere_md.hpp"
#include "mesopart/io/checkpoint_fingerprint.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// One row of the event-driven thermo CSV: the state at `time`, and the collision statistics of
/// the window since the previous row.
struct EventDrivenSample {
  double time = 0.0;
  std::uint64_t collisions = 0;  ///< in the window
  double temperature = 0.0;      ///< all degrees of freedom (spheres: 3N - 3; cubes: 6N - 3)
  double translational_temperature = 0.0;
  double rotational_temperature = 0.0;  ///< cubes only (0 for spheres)
  double compressibility_factor = 0.0;  ///< Z = PV/(NkT) from the window's collision virial
  double pressure = 0.0;
  double packing_fraction = 0.0;
  double collision_rate = 0.0;  ///< collisions per body per unit time, 2 n / (N t)
  double cubatic_order = 0.0;   ///< cubes only: P4 of the three body axes
};

/// What to do during the run (times in simulation time units).
struct EventDrivenSchedule {
  double equilibrate = 0.0;   ///< run first, unrecorded (statistics reset after it)
  double duration = 1.0;      ///< the recorded run, after equilibration
  double sample_every = 0.1;  ///< time between thermo rows
  /// Every this many samples: an RDF frame, an MSD frame and (trajectory_every) a trajectory
  /// frame; 0 turns each off.
  std::uint64_t rdf_every = 0, msd_every = 0, trajectory_every = 0;
  double rdf_r_max = 0.0;  ///< in units of rdf_length
  int rdf_bins = 100;
  double rdf_length = 1.0;  ///< the length r is measured in (sphere diameter, cube edge)
  std::optional<std::pair<double, double>> msd_fit;  ///< Einstein fit window (t_min, t_max)
  std::string thermo_path, trajectory_path, rdf_path, msd_path, msd_fit_path;
  /// Checkpoints (written atomically): every this many samples (0: none) and, when
  /// checkpoint_final, after the last sample. checkpoint_path may contain "{sample}" (or
  /// "{step}"), replaced by the sample number; empty: none at all.
  std::uint64_t checkpoint_every = 0;
  bool checkpoint_final = false;
  std::string checkpoint_path;
};

class EventDrivenSimulation {
 public:
  /// Hard spheres: `system` holds their box, positions, velocities, radii and masses; it is
  /// also the frame written to trajectories.
  EventDrivenSimulation(System system, HardSphereOptions options = {});
  /// Hard cubes of edge `edge` (the engine is built by the caller, e.g. cube_lattice).
  EventDrivenSimulation(HardPolyhedronMD cubes, double edge);

  bool has_cubes() const { return cubes_ != nullptr; }
  HardSphereMD* spheres() { return spheres_.get(); }
  HardPolyhedronMD* cubes() { return cubes_.get(); }
  std::size_t size() const;
  double time() const;
  const Box& box() const;
  double packing_fraction() const;

  /// Hard spheres only: Lubachevsky-Stillinger growth to a packing fraction (see
  /// HardSphereMD::compress). Throws Error for cubes.
  CompressionResult compress(const CompressionParams& params);

  void run_until(double t);
  void reset_statistics();
  /// The state now, with the statistics of the window since the last reset.
  EventDrivenSample sample() const;
  std::vector<Vec3> unwrapped_centres() const;
  std::vector<Vec3> wrapped_centres() const;
  void check_no_overlaps() const;
  /// The particle frame now (spheres: the spheres; cubes: one particle per cube centre, of
  /// radius edge/2, species "cube", with its angular velocity), for the writers.
  System frame() const;
  /// Writes frame() as one extxyz frame; cubes also get omega:R:3 and orientation:R:4.
  void write_trajectory_frame(std::ostream& out) const;

  /// Runs the schedule, writing its files (and checkpoints, when the schedule asks); after
  /// load_state it continues the checkpointed run instead. `progress(done, total)` after every
  /// sample (done counts from the start of the whole run); `equilibration_progress(fraction)`
  /// every N collisions of the equilibration (the run is the same with or without either).
  /// Returns the last sample.
  EventDrivenSample run(const EventDrivenSchedule& schedule,
                        const std::function<void(std::uint64_t, std::uint64_t)>& progress = {},
                        const std::function<void(double)>& equilibration_progress = {});
  /// Polled after every sample: when it returns true, run() stops after that sample, writes a
  /// checkpoint of it (to the schedule's checkpoint_path, when there is one) and its analysis
  /// files as at the end, and stopped_at() tells the sample. The CLI's SIGINT/SIGTERM handler
  /// feeds it.
  void set_stop_check(std::function<bool()> check) { stop_check_ = std::move(check); }
  /// The sample the last run() stopped after on the stop check (none: it ran to its end).
  std::optional<std::uint64_t> stopped_at() const { return stopped_at_; }

  /// The Einstein fit of the last run() with an msd_fit window, if it could be made.
  const std::optional<DiffusionFit>& diffusion() const { return diffusion_; }

  // ---- checkpoints and resume ----
  /// Reads a checkpoint that run() wrote (read_checkpoint: refuses a missing, foreign,
  /// truncated or corrupt file) and loads it; see load_state.
  void load_checkpoint(const std::string& path);
  /// Loads a checkpoint payload into this simulation, which must have been built from the input
  /// that wrote it: the engine state now (time() is the checkpoint's), and the run's position
  /// (sample, start of the recorded window, analysis sums, output file sizes) for the next
  /// run(), which then continues after that sample exactly as the uninterrupted run did —
  /// no equilibration, the thermo and trajectory files cut back to their size at the
  /// checkpoint and appended to. Throws Error, located at `source`, for a step-based
  /// checkpoint, the other shape, or a different count, box, shape size or mass.
  void load_state(const std::vector<unsigned char>& payload, const std::string& source);
  /// What identifies the input (the TOML reader sets it): checkpoints record it, and
  /// load_state refuses one whose structure differs (checkpoint_fingerprint.hpp).
  void set_fingerprint(InputFingerprint fingerprint) { fingerprint_ = std::move(fingerprint); }
  /// Run-control values the last load_state took from the input although the checkpoint had
  /// others (e.g. a longer event_driven.time).
  const std::vector<std::string>& resume_notes() const { return resume_notes_; }
  /// The sample of the loaded checkpoint that the next run() continues after (none: run()
  /// starts from the beginning).
  std::optional<std::uint64_t> resumed_sample() const;
  /// The checkpoint files the last run() wrote, in order.
  const std::vector<std::string>& checkpoints_written() const { return checkpoints_; }
  /// `pattern` with "{sample}" (or "{step}") replaced by `sample`.
  static std::string checkpoint_path_for(const std::string& pattern, std::uint64_t sample);
  /// The thermo rows of a schedule: round(duration / sample_every), at least 1.
  static std::uint64_t sample_count(const EventDrivenSchedule& schedule);

 private:
  /// Where a loaded checkpoint left the run (consumed by the next run()).
  struct ResumePoint {
    std::string source;
    std::uint64_t sample = 0;
    double start = 0.0;
    double sample_every = 0.0;
    std::uint64_t rdf_every = 0, msd_every = 0, trajectory_every = 0;
    EventDrivenSample last;
    bool has_thermo = false, has_trajectory = false;
    std::uint64_t thermo_bytes = 0, trajectory_bytes = 0;
    bool has_rdf = false, has_msd = false;
    std::vector<unsigned char> rdf, msd;  ///< the accumulators' saved states
  };

  System system_;  ///< spheres: the particles; cubes: unused
  std::unique_ptr<HardSphereMD> spheres_;
  std::unique_ptr<HardPolyhedronMD> cubes_;
  double edge_ = 0.0;
  std::optional<DiffusionFit> diffusion_;
  std::optional<ResumePoint> resume_;
  std::vector<std::string> checkpoints_;
  InputFingerprint fingerprint_;
  std::vector<std::string> resume_notes_;
  std::function<bool()> stop_check_;
  std::optional<std::uint64_t> stopped_at_;
};

/// The header of the event-driven thermo CSV.
std::string event_driven_thermo_header();

}  // namespace mesopart
