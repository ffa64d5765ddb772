// write_file_atomically: replaces a file's content all at once. The bytes go to a temp file in
// the same directory, are flushed to disk, then renamed over the target, so a crash or a full
// disk leaves either the old file or the new one at `path`, never a half-written one.
#pragma once
#include <string>
#include <string_view>

namespace mesopart {

/// Writes `bytes` to `path` through `path + ".tmp.<pid>"`, fsync and rename. On any failure the
/// temp file is removed and an Error naming the path and the system's reason is thrown.
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace mesopart
