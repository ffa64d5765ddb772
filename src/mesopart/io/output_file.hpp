// OutputFile: a file a run appends to as it goes (thermo CSV, trajectories, the granular and
// order CSVs), shared by the step-based writers and the event-driven run. It carries the crash
// consistency of those files: sync() flushes to the disk and returns the length that a
// checkpoint records, and on a resume resume_at() cuts the file back to that length before the
// first append, so the rows a killed run wrote after its last checkpoint are not written twice
// and a row cut in half by the kill is gone (docs/outputs.md, "What survives a crash").
#pragma once
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

namespace mesopart {

/// Opened at its first write, not when the run is built: a run whose set-up check fails (a time
/// step too large, walls that cross, overlaps) leaves every file of an earlier run in the same
/// directory untouched. Construction checks that the file can be written (opening it for
/// appending, which changes nothing), so a bad path still fails at once. On the first write it
/// is truncated (or appended to, on a resume) and, unless appending, `header` goes first.
class OutputFile {
 public:
  OutputFile() = default;
  OutputFile(std::string path, bool append, std::string header = {});
  /// The stream, opened on first use; throws a clear Error if it cannot be.
  std::ostream& operator*();
  std::ostream* operator->() { return &**this; }
  /// A file was configured (an empty OutputFile stands for "no such output").
  explicit operator bool() const { return !path_.empty(); }
  /// Opens the file if no row was written yet (so it exists, with its header), then flushes.
  /// Observers call it from finish(), which runs only once a run has started.
  void flush();
  /// flush(), then fsync: the bytes written so far are on the disk. Returns the file's length,
  /// which a checkpoint records (0 for what is not a regular file, e.g. /dev/null). Throws
  /// Error when a write failed (a full disk) or the file is gone.
  std::uint64_t sync();
  /// A resumed run's file had `bytes` bytes when the checkpoint `source` was written. Checks
  /// now that it has at least that many (Error naming the file and the checkpoint otherwise:
  /// the resume went into another directory, or the file was cut); the first write then cuts
  /// it back to `bytes` and appends. Call before the first write.
  void resume_at(std::uint64_t bytes, const std::string& source);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool append_ = false;
  std::string header_;
  std::optional<std::uint64_t> cut_to_;  ///< set by resume_at, applied at the first write
  std::unique_ptr<std::ofstream> out_;
};

/// An OutputFile for `path` (appending when `append`, a resumed run), with `header` written
/// first on a fresh file; throws a clear Error now if the path cannot be written.
OutputFile open_output(const std::string& path, bool append, std::string header = {});

}  // namespace mesopart
