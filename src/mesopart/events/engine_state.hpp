// Helpers the event-driven engines share for their checkpoint state (save_state/load_state):
// the box they were built in, written and then checked on loading. Internal to events/.
#pragma once
#include <fmt/format.h>

#include <cstdint>

#include "mesopart/core/box.hpp"
#include "mesopart/core/bytes.hpp"
#include "mesopart/core/error.hpp"

namespace mesopart::engine_state {

inline constexpr const char* kResumeHint = "resume with the input file that wrote the checkpoint";

inline void save_box(ByteWriter& out, const Box& box) {
  out.put(box.lo());
  out.put(box.hi());
  for (int d = 0; d < 3; ++d) out.put<std::uint8_t>(box.periodic(d) ? 1 : 0);
}

/// Reads a box save_box wrote and throws Error unless it is exactly `box`; `bodies` names what
/// the engine holds ("spheres", "cubes").
inline void check_box(ByteReader& in, const Box& box, const char* bodies) {
  const Vec3 lo = in.get<Vec3>(), hi = in.get<Vec3>();
  bool periodic_same = true;
  for (int d = 0; d < 3; ++d) periodic_same &= (in.get<std::uint8_t>() != 0) == box.periodic(d);
  if (!(lo == box.lo()) || !(hi == box.hi()) || !periodic_same)
    throw Error(fmt::format("the checkpoint's {} are in a box {:.17g} x {:.17g} x {:.17g}, the "
                            "input's in {:.17g} x {:.17g} x {:.17g}",
                            bodies, hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, box.length(0),
                            box.length(1), box.length(2)),
                "checkpoint", kResumeHint);
}

}  // namespace mesopart::engine_state
