// The member functions of EventEngineCore. Only an engine's .cpp includes this, next to its own
// physics, and instantiates EventEngineCore<Engine> there explicitly (see event_engine_core.hpp):
// the loop then inlines the engine's collide and predict.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesopart/core/error.hpp"
#include "mesopart/events/engine_state.hpp"
#include "mesopart/events/event_engine_core.hpp"

namespace mesopart {

template <class Derived>
EventEngineCore<Derived>::EventEngineCore(const char* where, const Box& box, double time)
    : where_(where), box_(box), time_(time) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) all_offsets_.push_back({dx, dy, dz});
}

// ---- events ----

template <class Derived>
std::uint64_t EventEngineCore<Derived>::process(double t_stop, std::uint64_t max_collisions) {
  const auto base_limit = static_cast<std::size_t>(self().options_.queue_events_per_particle *
                                                   static_cast<double>(size())) +
                          1024;
  std::uint64_t done = 0;
  while (done < max_collisions) {
    if (queue_.size() > std::max(base_limit, compact_above_)) {
      queue_.compact(counter_);
      // 1.5 times what survived at least, so that a queue full of current events is not
      // compacted over and over (O(N) each time): the cost stays amortised O(1) per push. An
      // engine without it (compact_above_ stays 0) compacts at base_limit only, which its
      // checkpoint format and its recorded trajectories assume.
      if constexpr (Derived::kGrowCompactionLimit)
        compact_above_ = queue_.size() + queue_.size() / 2;
    }
    const Event* top = queue_.top_current(counter_);
    if (top == nullptr || top->time > t_stop) break;
    const Event event = *top;
    queue_.pop();
    time_ = std::max(time_, event.time);
    if (event.kind == kCellCrossing)
      cross_cell(event);
    else
      done += self().handle_pair_event(event);
  }
  return done;
}

template <class Derived>
void EventEngineCore<Derived>::predict_crossing(std::uint32_t i) {
  const auto& flight = self().flight_[i];
  const CellCoord& cell = grid_.cell_of(i);
  double dt_min = std::numeric_limits<double>::infinity();
  int axis_min = 0, dir_min = 1;
  for (int d = 0; d < 3; ++d) {
    const double v = flight.v[d];
    if (v == 0.0) continue;
    const int dir = v > 0.0 ? 1 : -1;
    const double dt = (grid_.face(d, cell[d], dir) - flight.x[d]) / v;
    if (dt < dt_min) {
      dt_min = dt;
      axis_min = d;
      dir_min = dir;
    }
  }
  next_crossing_[i] = std::numeric_limits<double>::infinity();
  if (dt_min == std::numeric_limits<double>::infinity()) return;  // at rest
  // A round-off past the face gives dt < 0: cross now.
  const double t = std::max(time_, flight.t_last + std::max(dt_min, 0.0));
  next_crossing_[i] = t;
  queue_.push({t, i, Event::no_particle, counter_[i], 0, kCellCrossing,
               static_cast<std::int16_t>(2 * axis_min + (dir_min > 0 ? 1 : 0))});
}

template <class Derived>
void EventEngineCore<Derived>::cross_cell(const Event& event) {
  const std::uint32_t i = event.a;
  const int axis = event.detail / 2;
  const int dir = (event.detail % 2) == 1 ? 1 : -1;
  self().advance(i, time_);
  CellCoord cell = grid_.cell_of(i);
  cell[axis] += dir;
  const int n_cells = grid_.cells_per_axis()[axis];
  if (cell[axis] == n_cells || cell[axis] < 0) {
    cell[axis] -= dir * n_cells;
    self().flight_[i].x[axis] -= dir * box_.length(axis);
    image_[i][axis] += dir;
  }
  grid_.move(i, cell);
  ++cell_crossings_;
  // The trajectory is unchanged, but contacts left unscheduled because they lay beyond this
  // crossing must be found now, and pending events may name images seen from the old cell:
  // drop i's events and predict its whole new neighbourhood.
  ++counter_[i];
  predict_crossing(i);
  self().predict(i, Event::no_particle);
}

template <class Derived>
void EventEngineCore<Derived>::restart_queue() {
  for (auto& c : counter_) ++c;
  queue_.clear();
  queue_.reserve(static_cast<std::size_t>(self().options_.queue_events_per_particle * size()) +
                 1024);
  for (std::uint32_t i = 0; i < size(); ++i) predict_crossing(i);
}

// ---- running ----

template <class Derived>
void EventEngineCore<Derived>::run_until(double t) {
  if (!(t >= time_))
    throw Error(fmt::format("run_until({}) lies before the current time {}", t, time_), where_);
  process(t, std::numeric_limits<std::uint64_t>::max());
  time_ = t;
  self().synchronise();
}

template <class Derived>
void EventEngineCore<Derived>::run_until(double t, std::uint64_t block,
                                         const std::function<void(double)>& progress) {
  if (!(t >= time_))
    throw Error(fmt::format("run_until({}) lies before the current time {}", t, time_), where_);
  if (block > 0 && progress)
    while (process(t, block) == block) progress(time_);
  process(t, std::numeric_limits<std::uint64_t>::max());
  time_ = t;
  self().synchronise();
}

template <class Derived>
void EventEngineCore<Derived>::run_collisions(std::uint64_t count) {
  process(std::numeric_limits<double>::infinity(), count);
  self().synchronise();
}

template <class Derived>
void EventEngineCore<Derived>::reset_statistics() {
  collisions_ = 0;
  virial_sum_ = 0.0;
  statistics_start_ = time_;
}

template <class Derived>
double EventEngineCore<Derived>::compressibility_factor() const {
  const double t = observation_time();
  if (!(t > 0.0))
    throw Error("no observation time yet: run before asking for the pressure", where_);
  return 1.0 + virial_sum_ / (3.0 * static_cast<double>(size()) * self().temperature() * t);
}

template <class Derived>
double EventEngineCore<Derived>::pressure() const {
  return static_cast<double>(size()) * self().temperature() * compressibility_factor() /
         box_.volume();
}

template <class Derived>
void EventEngineCore<Derived>::require_box_fits(double diameter, const char* name,
                                                const char* hint) const {
  for (int d = 0; d < 3; ++d)
    if (box_.length(d) < 2.0 * diameter)
      throw Error(fmt::format("the box is {} long on axis {}, shorter than twice the {} {} (the "
                              "nearest periodic image would be ambiguous)",
                              box_.length(d), "xyz"[d], name, diameter),
                  where_, hint);
}

// ---- checkpoints ----

template <class Derived>
void EventEngineCore<Derived>::save_preamble(ByteWriter& out, const char* tag) const {
  out.put_string(tag);
  out.put<std::uint64_t>(size());
  engine_state::save_box(out, box_);
}

template <class Derived>
void EventEngineCore<Derived>::check_preamble(ByteReader& in, const char* tag, const char* engine,
                                              const char* bodies) const {
  if (in.get_string() != tag)
    throw Error(fmt::format("the checkpoint does not hold a {} engine state", engine), "checkpoint",
                engine_state::kResumeHint);
  const auto n = in.get<std::uint64_t>();
  if (n != size())
    throw Error(fmt::format("the checkpoint holds {} {}, the input {}", n, bodies, size()),
                "checkpoint", engine_state::kResumeHint);
  engine_state::check_box(in, box_, bodies);
}

template <class Derived>
void EventEngineCore<Derived>::save_counters(ByteWriter& out) const {
  out.put_vector(counter_);
  out.put_vector(next_crossing_);
}

template <class Derived>
void EventEngineCore<Derived>::load_counters(ByteReader& in, CoreCheckpoint& core) const {
  core.counter = in.get_vector<std::uint32_t>();
  core.next_crossing = in.get_vector<double>();
}

template <class Derived>
void EventEngineCore<Derived>::save_calendar(ByteWriter& out) const {
  grid_.save_state(out);
  queue_.save_state(out);
}

template <class Derived>
void EventEngineCore<Derived>::load_calendar(ByteReader& in, CoreCheckpoint& core) const {
  core.grid.load_state(in, size());
  core.queue.load_state(in, size());
}

template <class Derived>
void EventEngineCore<Derived>::save_statistics(
    ByteWriter& out, std::initializer_list<std::uint64_t> engine_counts) const {
  out.put(collisions_);
  out.put(total_collisions_);
  out.put(cell_crossings_);
  for (const std::uint64_t c : engine_counts) out.put(c);
  out.put(virial_sum_);
  out.put(statistics_start_);
}

template <class Derived>
void EventEngineCore<Derived>::load_statistics(ByteReader& in, CoreCheckpoint& core,
                                               std::span<std::uint64_t> engine_counts) const {
  core.collisions = in.get<std::uint64_t>();
  core.total_collisions = in.get<std::uint64_t>();
  core.cell_crossings = in.get<std::uint64_t>();
  for (std::uint64_t& c : engine_counts) c = in.get<std::uint64_t>();
  core.virial_sum = in.get<double>();
  core.statistics_start = in.get<double>();
}

template <class Derived>
void EventEngineCore<Derived>::commit(CoreCheckpoint&& core) {
  time_ = core.time;
  image_ = std::move(core.image);
  counter_ = std::move(core.counter);
  next_crossing_ = std::move(core.next_crossing);
  grid_ = std::move(core.grid);
  queue_ = std::move(core.queue);
  collisions_ = core.collisions;
  total_collisions_ = core.total_collisions;
  cell_crossings_ = core.cell_crossings;
  virial_sum_ = core.virial_sum;
  statistics_start_ = core.statistics_start;
}

}  // namespace mesopart
