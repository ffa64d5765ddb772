// Counter-based random numbers (Philox4x64-10 from Random123). A generator is keyed by
// (seed, stream) and counted by (step, a, b): the same key and counter give the same numbers
// on any thread or rank, so nothing depends on how the work is split. Every use names its
// StreamId from the one enum below, so two uses can never share a stream by accident.
#pragma once
#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace mesopart {

/// All random-number streams of the code, in one place.
enum class StreamId : std::uint64_t {
  initial_velocities = 1,
  random_insertion = 2,
  lattice_jitter = 3,
  dpd_pair_force = 4,
  langevin = 5,
  shape_sampling = 6,
  body_orientation = 7,
  body_velocities = 8,
  fibre_generation = 9,  // fibres/fibre_generation: positions, axes, lengths
};

class CounterRng {
 public:
  CounterRng(std::uint64_t seed, StreamId stream, std::uint64_t step, std::uint64_t a = 0,
             std::uint64_t b = 0)
      : key_{{seed, static_cast<std::uint64_t>(stream)}}, ctr_{{step, a, b, 0}} {}

  /// A raw 64-bit word.
  std::uint64_t next_u64() {
    if (used_ == 4) refill();
    return block_.v[used_++];
  }
  /// Uniform on (0, 1): never exactly 0 or 1 (safe for log).
  double uniform() { return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53; }
  /// Uniform on (-sqrt(3), sqrt(3)): zero mean, unit variance, cheap.
  double uniform_unit_variance() { return std::numbers::sqrt3 * (2.0 * uniform() - 1.0); }
  /// Standard normal (Box-Muller, one of the pair; the other is kept for the next call).
  double normal() {
    if (has_spare_) { has_spare_ = false; return spare_; }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  using Philox = r123::Philox4x64;
  void refill() {
    block_ = Philox()(ctr_, key_);
    ctr_.v[3] += 1;
    used_ = 0;
  }
  Philox::key_type key_;
  Philox::ctr_type ctr_;
  Philox::ctr_type block_{};
  int used_ = 4;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace mesopart
