// write_file_atomically: replaces a file's content all at once. The bytes go to a temp file in
// the same directory, are flushed to disk, then renamed over the target, so a crash or a full
// disk leaves either the old file or the new one at `path`, never a half-written one.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace mesopart {

/// Writes `bytes` to `path` through `temp_path_for(path, pid)`, fsync and rename. On any failure
/// the temp file is removed and an Error naming the path and the system's reason is thrown.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// `path + ".tmp." + pid`: the temp file process `pid` writes `path` through.
std::string temp_path_for(const std::string& path, long pid);

/// A temp file remove_stale_temp_files removed, and the process that had written it.
struct StaleTempFile {
  std::string path;
  long pid = 0;
};

/// A process killed while it wrote `target` (kill -9, a power cut) leaves its temp file
/// behind. Removes the temp files of `target` whose process is gone, and returns them. `target`
/// may be a pattern: "{step}" or "{sample}" in its file name stand for any number (a checkpoint
/// per step). The temp file of a live process is kept, since another run may be writing into
/// the same directory and removing it would make that run's rename fail; one of this very
/// process counts as gone (it has not written yet, so the pid was an earlier process's, as
/// happens in containers). Call it before the run writes anything.
std::vector<StaleTempFile> remove_stale_temp_files(const std::string& target);

}  // namespace mesopart
