// EventEngineCore<Derived>: what the event-driven engines (HardSphereMD, HardPolyhedronMD)
// share, as a CRTP base: the clock, the cell grid and the event queue, the event loop with its
// queue compaction, cell crossings, the collision statistics and the parts of the checkpoint that
// every engine writes. The engine (Derived) keeps the physics: its Flight, predictions,
// collisions and any event kinds of its own.
//
// CRTP rather than virtual functions: the loop calls collide and predict once per event, and
// they must inline into it as they did when each engine had its own loop. The member functions
// are defined in event_engine_core_impl.hpp, which only the engines' .cpp files include; each of
// them instantiates its base explicitly, so other translation units call those instances and never
// compile a loop without the engine's physics in sight.
//
// Derived (which befriends this base) provides:
//   flight_                      a vector of Flight with x, t_last (the time x refers to), v
//   options_.queue_events_per_particle
//   advance(i, t), synchronise(), predict(i, exclude), temperature()
//   handle_pair_event(event)     an event of any kind but kCellCrossing; returns the collisions
//                                it counts towards run_collisions
//   kGrowCompactionLimit         whether the compaction threshold follows the surviving events
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <vector>

#include "mesopart/core/box.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/events/event_cell_grid.hpp"
#include "mesopart/events/event_queue.hpp"

namespace mesopart {

template <class Derived>
class EventEngineCore {
 public:
  // ---- running ----
  /// Processes every event up to time t (>= time()) and brings every particle to t.
  void run_until(double t);
  /// run_until(t), calling progress(time()) after every `block` collisions (for a progress
  /// line): the same events in the same order, only the loop is cut, so the run is bit for
  /// bit that of run_until(t).
  void run_until(double t, std::uint64_t block, const std::function<void(double)>& progress);
  /// Processes events until `count` more collisions have happened, and brings every particle to
  /// the time of the last one.
  void run_collisions(std::uint64_t count);
  /// Starts a new observation window: collision count, virial sum and t_obs restart now.
  void reset_statistics();

  // ---- state ----
  double time() const { return time_; }
  std::size_t size() const { return self().flight_.size(); }
  const Box& box() const { return box_; }

  // ---- observables (kB = 1) ----
  /// Collisions since the last reset_statistics().
  std::uint64_t collisions() const { return collisions_; }
  std::uint64_t total_collisions() const { return total_collisions_; }
  /// Time since the last reset_statistics() (t_obs).
  double observation_time() const { return time_ - statistics_start_; }
  /// Sum over collisions since the reset of r_ab . J_a, with r_ab = r_a - r_b (centres, nearest
  /// image) at contact and J_a the impulse on a; positive for repulsion.
  double collision_virial_sum() const { return virial_sum_; }
  /// Z = PV/(NkT) = 1 + collision_virial_sum / (3 N kT t_obs), kT = temperature() (for bodies
  /// the molecular Z, from the centres).
  double compressibility_factor() const;
  /// P = N kT Z / V.
  double pressure() const;

  // ---- diagnostics ----
  const CellCoord& cells_per_axis() const { return grid_.cells_per_axis(); }
  std::uint64_t cell_crossings() const { return cell_crossings_; }
  std::size_t queue_size() const { return queue_.size(); }
  std::uint64_t stale_events() const { return queue_.stale_dropped(); }

 protected:
  /// Every engine schedules cell crossings as this kind; its own kinds take the others.
  static constexpr std::uint16_t kCellCrossing = 1;
  /// Cells are this factor wider than the contact reach (largest diameter, circumscribed
  /// diameter), so that a particle a round-off outside its stored cell still finds every contact
  /// partner in the neighbouring cells.
  static constexpr double kCellWidthMargin = 1.0 + 1e-10;

  /// `where` names the engine in Error messages; it must outlive the engine (a literal).
  EventEngineCore(const char* where, const Box& box, double time);

  Derived& self() { return static_cast<Derived&>(*this); }
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  /// Processes events up to t_stop or until `max_collisions` collisions; returns how many it
  /// processed (fewer than max_collisions: the next event lies beyond t_stop).
  std::uint64_t process(double t_stop, std::uint64_t max_collisions);
  /// Schedules i's next cell crossing and records its time in next_crossing_.
  void predict_crossing(std::uint32_t i);
  void cross_cell(const Event& event);
  /// The start of a full re-prediction: invalidates every pending event, empties the queue and
  /// schedules every crossing (pair predictions read both partners' next crossings).
  void restart_queue();
  /// Calls visit(j, shift) for every particle j listed in the 27 (cell, image)s around i's cell,
  /// i itself included: j is seen from i at its position + shift * L.
  template <class Visit>
  void for_each_neighbor(std::uint32_t i, Visit&& visit) const {
    const CellCoord& cell = grid_.cell_of(i);
    for (const CellCoord& o : all_offsets_) {
      const auto nb = grid_.neighbor(cell, o);
      for (const std::uint32_t j : grid_.members(nb.cell)) visit(j, nb.shift);
    }
  }
  /// Throws Error unless every axis of the box is at least twice `diameter` long, so that the
  /// nearest periodic image of a contact partner is unique; `name` says which diameter.
  void require_box_fits(double diameter, const char* name, const char* hint) const;

  // ---- checkpoints ----
  // The engines' formats interleave their own fields with these shared runs, so the runs are
  // separate helpers; loading reads into a CoreCheckpoint and commits it only once the whole
  // checkpoint has been read and checked.
  struct CoreCheckpoint {
    double time = 0.0;
    std::vector<Image> image;
    std::vector<std::uint32_t> counter;
    std::vector<double> next_crossing;
    EventCellGrid grid;
    EventQueue queue;
    std::uint64_t collisions = 0, total_collisions = 0, cell_crossings = 0;
    double virial_sum = 0.0, statistics_start = 0.0;
  };
  /// The opening: the engine's tag, the particle count and the box.
  void save_preamble(ByteWriter& out, const char* tag) const;
  /// Reads what save_preamble wrote; throws Error for another tag ("the checkpoint does not hold
  /// a <engine> engine state"), another count or another box (`bodies`: "spheres", "bodies").
  void check_preamble(ByteReader& in, const char* tag, const char* engine,
                      const char* bodies) const;
  /// The counters and next crossing times, per particle.
  void save_counters(ByteWriter& out) const;
  void load_counters(ByteReader& in, CoreCheckpoint& core) const;
  /// The cell grid with its member order and the queue in its heap order.
  void save_calendar(ByteWriter& out) const;
  void load_calendar(ByteReader& in, CoreCheckpoint& core) const;
  /// Collisions, total collisions and crossings, then the engine's own counts, then the virial
  /// sum and the start of the observation window.
  void save_statistics(ByteWriter& out, std::initializer_list<std::uint64_t> engine_counts) const;
  void load_statistics(ByteReader& in, CoreCheckpoint& core,
                       std::span<std::uint64_t> engine_counts) const;
  void commit(CoreCheckpoint&& core);

  const char* where_;
  Box box_;
  double time_ = 0.0;
  // Per particle, in the engine's order.
  std::vector<Image> image_;
  std::vector<std::uint32_t> counter_;  ///< bumped when the trajectory or the cell changes
  std::vector<double> next_crossing_;   ///< time of the scheduled cell crossing

  EventCellGrid grid_;
  EventQueue queue_;
  /// With kGrowCompactionLimit: 1.5 x the events the last compaction kept.
  std::size_t compact_above_ = 0;
  std::vector<CellCoord> all_offsets_;  ///< the 27 neighbour offsets

  std::uint64_t collisions_ = 0, total_collisions_ = 0, cell_crossings_ = 0;
  double virial_sum_ = 0.0;
  double statistics_start_ = 0.0;
};

}  // namespace mesopart
