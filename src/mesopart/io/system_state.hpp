// save_system / load_system: the System's part of a checkpoint payload — its STATE: box (a
// barostat moves it), seed, clock and the local particles and rigid bodies, bit for bit. The
// species table is structure (frozen flags, prescribed motion): the input rebuilds it and the
// checkpoint fingerprint checks it, so it is not stored here. dt is run control: stored, not
// restored. Ghosts are derived data (the Comm rebuilds them), so they are not saved and a
// loaded System has none.
#pragma once
#include "mesopart/core/bytes.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

/// Appends the System's state to `out`. Doubles are stored as raw bytes (host byte order), so
/// a resumed run sees exactly the numbers it stopped with.
void save_system(ByteWriter& out, const System& system);
/// Replaces `system`'s box, seed, step, time, particles and bodies with what `in` holds next;
/// its species and dt stay (they come from the input). Returns the dt the checkpoint's run
/// used. Throws Error if the data is not a System section or is inconsistent (a particle of a
/// species `system` does not have), leaving `system` untouched.
double load_system(ByteReader& in, System& system);

}  // namespace mesopart
