// HardSphereMD: exact event-driven molecular dynamics of hard spheres (per-particle radius and
// mass) in a periodic box — ballistic flight between elastic collisions, an EventQueue with
// lazy invalidation, an EventCellGrid with cell-crossing events and delayed state updates
// (a particle is advanced only when it takes part in an event). Lubachevsky-Stillinger growth
// compresses to a packing fraction. It is the reference the soft fused-sphere bodies are
// compared with, and reads from / writes into a System so analyses and writers work on it.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/vec3.hpp"
#include "mesopart/events/event_cell_grid.hpp"
#include "mesopart/events/event_engine_core.hpp"
#include "mesopart/events/event_queue.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// pi / sqrt(18): the densest packing of equal spheres (Kepler, Hales).
inline constexpr double kMonodisperseMaxPackingFraction = 0.74048048969306104;

struct HardSphereOptions {
  /// Cap on the cells per axis (0: none). 1 makes every particle a neighbour of every other
  /// (the O(N^2) mode), still exact. Tests use it; runs leave it at 0.
  int max_cells_per_axis = 0;
  /// Cells are at least the largest diameter wide. With fewer than 3 such cells on an axis the
  /// grid still works (each periodic image is visited once, so it is exact) but does more work
  /// per event; false refuses such a box with an Error instead.
  bool allow_fewer_than_3_cells = true;
  /// Relative overlap |r_ij| < (1 - overlap_tolerance) sigma_ij that check_no_overlaps() and the
  /// start check refuse.
  double overlap_tolerance = 1e-9;
  /// The queue is compacted (stale events dropped) when it holds more than this many events
  /// per particle (or 1.5 times what the last compaction kept, if more). About 2-3 per particle are
  /// current in a fluid; 4 measured fastest (smaller heap, fewer cache misses) at N = 10^3-10^5.
  double queue_events_per_particle = 4.0;
};

/// Lubachevsky-Stillinger compression: every radius grows as r_i(t) = r_i0 (1 + gamma t), with
/// gamma = diameter_growth_rate / (largest start diameter), until the packing fraction is
/// target_packing_fraction; velocities are rescaled to kT every `rescale_every_collisions`
/// collisions (0: every N) and once at the end (growth heats the fluid).
struct CompressionParams {
  double target_packing_fraction = 0.5;
  double kT = 1.0;
  /// d(largest diameter)/dt in length per time; compare with the thermal speed sqrt(kT/m).
  /// Slower gives a better-equilibrated fluid; 0.1 sqrt(kT/m) is quick and fine below freezing.
  double diameter_growth_rate = 0.1;
  std::uint64_t rescale_every_collisions = 0;
  /// Give up (Error, "jammed?") after this many collisions per particle.
  double max_collisions_per_particle = 1e5;
  /// Called after every rescaling block with the fraction (0..1) of the growth time done, for
  /// a progress line; it only reads, so the compression is the same with or without it.
  std::function<void(double)> progress = {};
};

struct CompressionResult {
  double packing_fraction = 0.0;  ///< reached (equals the target to round-off)
  double duration = 0.0;          ///< simulated time the growth took
  std::uint64_t collisions = 0;
};

/// One collision, for observers: time, the tags of the pair, and the impulse on `tag_a`
/// (the one on tag_b is its negative); contact = r_a - r_b at contact (nearest image).
struct CollisionRecord {
  double time = 0.0;
  std::int64_t tag_a = 0, tag_b = 0;
  Vec3 impulse_on_a{};
  Vec3 contact{};
};

/// Running (run_until, run_collisions, reset_statistics), the clock, the collision statistics
/// (collisions, virial, compressibility_factor, pressure) and the queue diagnostics are
/// EventEngineCore's; what is here is the hard-sphere physics around them.
class HardSphereMD : public EventEngineCore<HardSphereMD> {
 public:
  /// Takes the local particles of `system` (x, v, mass, radius, tag, image; ghosts ignored),
  /// its box and clock. Throws Error for: no particles, a bounded axis, a non-positive or
  /// non-finite radius or mass, a non-finite position or velocity, a box shorter than twice the
  /// largest diameter on some axis, fewer than 3 cells when options forbid it, a packing
  /// fraction above the physical maximum, or two spheres overlapping (naming both tags and
  /// their distance).
  explicit HardSphereMD(const System& system, HardSphereOptions options = {});

  // ---- running ----
  /// Brings every particle to the current time() (positions only; trajectories unchanged).
  void synchronise();
  /// Compresses by Lubachevsky-Stillinger growth (see CompressionParams), then fixes the radii
  /// at exactly the target packing fraction, rescales velocities to kT and resets the
  /// statistics. Throws Error for a target below the current packing fraction or above the
  /// maximum (monodisperse: pi/sqrt(18) = 0.7405; polydisperse: 1, the space-filling bound —
  /// the real jamming point is lower and depends on the mixture, and a run stalled there stops
  /// with a "jammed?" Error), or a box too short for the final diameter.
  CompressionResult compress(const CompressionParams& params);
  /// Scales all velocities (centre-of-mass motion removed first) so that temperature() == kT,
  /// and re-predicts every event. Resets the statistics.
  void rescale_velocities(double kT);
  /// Called after every collision (for logs or collision-resolved analysis); empty to stop.
  void set_collision_observer(std::function<void(const CollisionRecord&)> observer) {
    observer_ = std::move(observer);
  }

  // ---- state ----
  /// Packing fraction sum (4/3) pi r_i^3 / V with the radii at time().
  double packing_fraction() const;
  /// Radius of the System's particle i (array order of the System the engine was built from).
  double radius(std::size_t i) const { return radius_at(rank_[i], time_); }
  /// Unwrapped positions x_i + image_i * L at time() (for the MSD), in array (System) order.
  std::vector<Vec3> unwrapped_positions() const;
  /// Tags in array (System) order.
  const std::vector<std::int64_t>& tags() const { return system_tag_; }
  /// Copies positions at time() (wrapped into the box, image counters updated), velocities,
  /// radii and the clock into `system`, whose locals must be the ones this engine was built
  /// from (same count and tags in the same order).
  void write_to(System& system) const;
  /// Throws Error naming the pair (tags, distance, sigma) if any two spheres overlap by more
  /// than the relative overlap_tolerance at time(). O(N) with the cell grid.
  void check_no_overlaps() const;

  // ---- observables (kB = 1) ----
  double kinetic_energy() const;
  Vec3 momentum() const;
  /// kT = sum m v^2 / (3N - 3): the centre-of-mass momentum is conserved, so 3 degrees of
  /// freedom carry no temperature.
  double temperature() const;
  /// Collisions per particle per unit time, 2 n_coll / (N t_obs) (each collision involves two).
  double collision_rate() const;

  // ---- checkpoints ----
  /// Writes the whole engine state verbatim: clock, every particle's flight (position at its
  /// last update, velocity, radius), images, masses, tags, counters, growth, the cell grid with
  /// its member order, the event queue in its heap order, and the statistics. Nothing is
  /// re-predicted, so saving never changes the run, and an engine that loads the state goes on
  /// exactly (bit for bit) as this one does — from any point, not only after run_until.
  void save_state(ByteWriter& out) const;
  /// Replaces this engine's state with one save_state wrote. This engine must have been built
  /// from the same input: the same particle count, box, tags and masses and the same options
  /// that shape the event order (max_cells_per_axis, queue_events_per_particle); otherwise it
  /// throws Error (where "checkpoint") saying what differs. Overlaps are checked after loading.
  void load_state(ByteReader& in);

 private:
  friend class EventEngineCore<HardSphereMD>;
  // The queue grows with the heap of a compressing fluid; the threshold follows what survives.
  static constexpr bool kGrowCompactionLimit = true;

  // What a collision prediction reads of a particle, in one 64-byte cache line: predictions
  // visit ~27 neighbours in random memory order, so one line per neighbour is what counts.
  struct alignas(64) Flight {
    Vec3 x;         ///< position at t_last, inside (up to round-off) its grid cell
    double t_last;  ///< the time x refers to
    Vec3 v;
    double radius_start;  ///< radius at growth_start_
  };
  enum EventKind : std::uint16_t { kCollision = 0 };  // and the core's kCellCrossing

  double radius_at(std::size_t i, double t) const {
    return flight_[i].radius_start * (1.0 + growth_rate_ * (t - growth_start_));
  }
  Vec3 position_at(std::size_t i, double t) const {
    return flight_[i].x + (t - flight_[i].t_last) * flight_[i].v;
  }
  void advance(std::uint32_t i, double t);
  /// Rebuilds the grid for cells at least `min_width` wide, puts the particles in cell order
  /// and re-predicts every event.
  void rebuild(double min_width);
  /// Reorders every per-particle array (and order_, rank_) by the grid cell of the particle
  /// (Morton order of the cells; stable, so deterministic). The grid must be reset, not filled.
  void sort_by_cell();
  void predict_all();
  /// Schedules i's collisions with the particles in the 27 neighbouring (cell, image)s that
  /// come before both partners' next crossings (so predict_crossing(i) first); skips `exclude`.
  void predict(std::uint32_t i, std::uint32_t exclude);
  /// Earliest contact time after time_ of a (a Flight at time_, see flight_now) and the image
  /// of j at shift * L (infinity: none).
  double contact_time(const Flight& a, std::uint32_t j, const CellCoord& shift) const;
  /// The only pair event is a collision: counts one towards run_collisions (the loop's budget
  /// is in predicted collisions, whether or not the pair still approaches).
  std::uint64_t handle_pair_event(const Event& event) {
    collide(event);
    return 1;
  }
  void collide(const Event& event);
  void validate_start(const System& system) const;
  double largest_diameter() const;
  /// All radii equal to a relative 1e-12.
  bool monodisperse() const;

  HardSphereOptions options_;
  // Per particle (array order of the System's locals).
  std::vector<Flight> flight_;
  /// Particle i's Flight advanced to time_ (a copy; the stored one is not touched).
  Flight flight_now(std::uint32_t i) const {
    Flight f = flight_[i];
    f.x = position_at(i, time_);
    f.t_last = time_;
    return f;
  }
  // (image_, counter_ and next_crossing_ are the core's.)
  std::vector<double> mass_;
  std::vector<std::int64_t> tag_;
  // The engine keeps its particles in cell order (sorted at every rebuild), so that the
  // neighbours a prediction visits lie close in memory: at 10^6 spheres this made collisions
  // ~1.6x faster than the System's (random insertion) order. order_[k] is the System index of
  // engine particle k, rank_ its inverse; system_tag_ the tags in System order.
  std::vector<std::uint32_t> order_, rank_;
  std::vector<std::int64_t> system_tag_;
  double growth_start_ = 0.0;
  /// Relative growth rate gamma: r_i(t) = radius_start (1 + gamma (t - growth_start_));
  /// 0 outside compression. One rate for all keeps the size ratios.
  double growth_rate_ = 0.0;

  std::function<void(const CollisionRecord&)> observer_;
};

// Instantiated in hard_sphere_md.cpp, with the physics the loop inlines.
extern template class EventEngineCore<HardSphereMD>;

}  // namespace mesopart
