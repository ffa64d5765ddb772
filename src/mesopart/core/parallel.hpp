// When a loop is worth threads: below this many iterations an OpenMP region costs more than
// it saves (thread wake-up is microseconds, milliseconds on a loaded machine). Every parallel
// loop in the engine is deterministic for any thread count, so this changes speed only.
#pragma once
#include <cstddef>

namespace mesopart {

inline constexpr std::size_t kParallelMinimum = 2048;

}  // namespace mesopart
