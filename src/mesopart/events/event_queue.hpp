// EventQueue: the time-ordered calendar of an event-driven simulation, a binary min-heap of
// Events with LAZY INVALIDATION. Each particle carries a counter that its engine bumps whenever
// the particle's trajectory changes; an Event remembers its participants' counters from when it
// was scheduled and is dropped unread when it reaches the top with a counter that has moved on.
// Shared by the hard-sphere and hard-polyhedron engines, so it knows nothing about physics.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "mesopart/core/bytes.hpp"

namespace mesopart {

/// One scheduled event. `kind` and `detail` are the engine's own (e.g. collision / cell
/// crossing, and the axis and direction of the crossing). A one-particle event has
/// b == Event::no_particle and its counter_b is ignored.
struct Event {
  static constexpr std::uint32_t no_particle = std::numeric_limits<std::uint32_t>::max();

  double time = 0.0;
  std::uint32_t a = no_particle;
  std::uint32_t b = no_particle;
  std::uint32_t counter_a = 0;  ///< a's trajectory counter when the event was scheduled
  std::uint32_t counter_b = 0;  ///< b's, when there is a b
  std::uint16_t kind = 0;
  std::int16_t detail = 0;
};

/// True while neither participant's trajectory has changed since the event was scheduled.
/// Counters are 32-bit and compared for equality only: wrap-around is harmless, because the
/// queue is compacted long before an event could outlive 2^32 bumps of its particle.
inline bool is_current(const Event& event, std::span<const std::uint32_t> counters) {
  return counters[event.a] == event.counter_a &&
         (event.b == Event::no_particle || counters[event.b] == event.counter_b);
}

class EventQueue {
 public:
  bool empty() const { return heap_.empty(); }
  /// Events held, stale ones included.
  std::size_t size() const { return heap_.size(); }
  void clear() { heap_.clear(); }
  void reserve(std::size_t n) { heap_.reserve(n); }

  void push(const Event& event) {
    heap_.push_back(event);
    std::push_heap(heap_.begin(), heap_.end(), later);
  }
  /// The earliest event, current or not. Queue must not be empty.
  const Event& top() const { return heap_.front(); }
  /// Removes the earliest event. Queue must not be empty.
  void pop() {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    heap_.pop_back();
  }

  /// Pops stale events off the top until a current one is there; returns it (still in the
  /// queue) or nullptr when none is left. `stale_dropped` counts what was discarded.
  const Event* top_current(std::span<const std::uint32_t> counters) {
    while (!heap_.empty()) {
      if (is_current(heap_.front(), counters)) return &heap_.front();
      pop();
      ++stale_dropped_;
    }
    return nullptr;
  }

  /// Drops every stale event and re-heapifies, O(size). Engines call it when the queue has
  /// grown to several times the number of particles, to bound memory and keep the heap shallow.
  void compact(std::span<const std::uint32_t> counters) {
    const auto first_stale = std::remove_if(
        heap_.begin(), heap_.end(), [&](const Event& e) { return !is_current(e, counters); });
    stale_dropped_ += static_cast<std::uint64_t>(heap_.end() - first_stale);
    heap_.erase(first_stale, heap_.end());
    std::make_heap(heap_.begin(), heap_.end(), later);
  }

  /// Stale events discarded so far (by top_current and compact).
  std::uint64_t stale_dropped() const { return stale_dropped_; }

  /// Writes the heap verbatim (its array order, field by field so no padding is written) and
  /// the stale count: a loaded queue pops the same events in the same order, ties included.
  void save_state(ByteWriter& out) const {
    out.put<std::uint64_t>(heap_.size());
    for (const Event& e : heap_) {
      out.put(e.time);
      out.put(e.a);
      out.put(e.b);
      out.put(e.counter_a);
      out.put(e.counter_b);
      out.put(e.kind);
      out.put(e.detail);
    }
    out.put(stale_dropped_);
  }
  /// Restores what save_state wrote; throws Error for an event naming a particle >= n_particles.
  void load_state(ByteReader& in, std::size_t n_particles) {
    const auto n = in.get<std::uint64_t>();
    std::vector<Event> heap;
    heap.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(n, 1u << 20)));
    for (std::uint64_t k = 0; k < n; ++k) {
      Event e;
      e.time = in.get<double>();
      e.a = in.get<std::uint32_t>();
      e.b = in.get<std::uint32_t>();
      e.counter_a = in.get<std::uint32_t>();
      e.counter_b = in.get<std::uint32_t>();
      e.kind = in.get<std::uint16_t>();
      e.detail = in.get<std::int16_t>();
      if (e.a >= n_particles || (e.b != Event::no_particle && e.b >= n_particles))
        throw Error("the saved event queue names a particle the engine does not have", "checkpoint",
                    "the checkpoint is corrupt or from another input");
      heap.push_back(e);
    }
    heap_ = std::move(heap);
    stale_dropped_ = in.get<std::uint64_t>();
  }

 private:
  // std heaps are max-heaps: "later" as the ordering puts the earliest event on top. Equal
  // times keep whatever order the heap gives them, which is deterministic for a given sequence
  // of pushes and pops.
  // A function object (not a function pointer), so the heap operations inline the comparison.
  struct Later {
    bool operator()(const Event& x, const Event& y) const { return x.time > y.time; }
  };
  static constexpr Later later{};

  std::vector<Event> heap_;
  std::uint64_t stale_dropped_ = 0;
};

}  // namespace mesopart
