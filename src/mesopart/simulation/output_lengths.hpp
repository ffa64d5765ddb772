// The checkpoint record of the output files' lengths (a step-based run's; the event-driven run
// keeps its two lengths in its own payload). Written after the observers' states: one entry per
// file an observer appends to, named by the observer and the file's name (not its directory:
// a run split over two output directories writes the same checkpoints), with its length at the
// checkpoint, after OutputFile::sync put it on the disk; an output counted in frames
// (FrameOutput: the H5MD file) records its number of frames the same way. A resume hands each file its length
// (OutputFile::resume_at), and the file is cut back to it before the resumed run appends.
// Entries are matched by name because a resume may add or drop stateless writers ([output] is
// run control, checkpoint_fingerprint.hpp): a writer the checkpoint does not know appends to its
// file as it finds it, and the entries of dropped writers are ignored.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mesopart/core/bytes.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

/// "OUTL": opens the record, so a layout mix-up reads as one, not as garbage lengths.
inline constexpr std::uint32_t kOutputLengthsTag = 0x4c54554f;

/// Syncs every file the observers append to and writes the record.
void save_output_lengths(ByteWriter& w, const std::vector<std::unique_ptr<Observer>>& observers);

/// Reads the record and gives every file its length. A checkpoint written before the record
/// existed ends where it would start: then nothing is read and the files are appended to as
/// they are. Throws Error when the record is damaged.
void load_output_lengths(ByteReader& r, const std::vector<std::unique_ptr<Observer>>& observers,
                         const std::string& source);

}  // namespace mesopart
