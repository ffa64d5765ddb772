// save_system / load_system: the System's part of a checkpoint payload — box, species table,
// seed, clock and the local particles, bit for bit. Ghosts are derived data (the Comm rebuilds
// them), so they are not saved and a loaded System has none.
#pragma once
#include "mesopart/core/bytes.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Appends the System's state to `out`. Doubles are stored as raw bytes (host byte order), so
/// a resumed run sees exactly the numbers it stopped with.
void save_system(ByteWriter& out, const System& system);
/// Replaces `system`'s box, species, seed, clock and particles with what `in` holds next.
/// Throws Error if the data is not a System section or is inconsistent.
void load_system(ByteReader& in, System& system);

}  // namespace mesopart
