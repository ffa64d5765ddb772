#include "mesopart/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr const char* kResumeHint =
    "resume into the output directory of the run that wrote the checkpoint, with its files as "
    "they were";

/// The size of `path` when it is a regular file; nullopt when it is missing or something else
/// (a device such as /dev/null, a pipe), which is neither measured nor cut.
std::optional<std::uint64_t> regular_file_size(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  return static_cast<std::uint64_t>(st.st_size);
}

}  // namespace

OutputFile::OutputFile(std::string path, bool append, std::string header)
    : path_(std::move(path)), append_(append), header_(std::move(header)) {
  // Can it be written? Appending creates nothing new in an existing file and truncates
  // nothing; a file that did not exist is removed again so a failed set-up leaves no trace.
  const bool existed = std::filesystem::exists(path_);
  {
    std::ofstream probe(path_, std::ios::out | std::ios::app);
    if (!probe)
      throw Error(fmt::format("cannot open '{}' for writing: {}", path_, std::strerror(errno)),
                  "output", "check that the directory exists and is writable");
  }
  if (!existed) {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
}

std::ostream& OutputFile::operator*() {
  if (!out_) {
    if (cut_to_ && regular_file_size(path_)) {
      std::error_code ec;
      std::filesystem::resize_file(path_, *cut_to_, ec);
      if (ec)
        throw Error(fmt::format("cannot cut '{}' back to its {} bytes at the checkpoint: {}",
                                path_, *cut_to_, ec.message()),
                    "output");
    }
    out_ = std::make_unique<std::ofstream>(
        path_, append_ ? std::ios::out | std::ios::app : std::ios::out | std::ios::trunc);
    if (!*out_)
      throw Error(fmt::format("cannot open '{}' for writing: {}", path_, std::strerror(errno)),
                  "output", "check that the directory exists and is writable");
    if (!append_ && !header_.empty()) *out_ << header_;
  }
  return *out_;
}

void OutputFile::flush() {
  if (path_.empty()) return;
  (**this).flush();  // at the end of a run: a file with no rows still gets its header
}

std::uint64_t OutputFile::sync() {
  if (path_.empty()) return 0;
  std::ostream& out = **this;
  out.flush();
  if (!out)
    throw Error(fmt::format("writing '{}' failed", path_), "output", "the disk may be full");
  // The ofstream does not give its descriptor away; fsync through a second one flushes the
  // same file (Linux and POSIX sync the file, not the descriptor). Without it, the checkpoint
  // that records this length could reach the disk before the rows it counts, and after a power
  // cut the file would be shorter than its checkpoint says.
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw Error(fmt::format("cannot reopen '{}' to flush it to disk: {}", path_,
                            std::strerror(errno)),
                "output", "was the file removed during the run?");
  struct stat st {};
  std::uint64_t length = 0;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    length = static_cast<std::uint64_t>(st.st_size);
    if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
      const int error = errno;
      ::close(fd);
      throw Error(fmt::format("cannot flush '{}' to disk: {}", path_, std::strerror(error)),
                  "output");
    }
  }
  ::close(fd);
  return length;
}

void OutputFile::resume_at(std::uint64_t bytes, const std::string& source) {
  if (out_)
    throw Error(fmt::format("'{}' was written to before the checkpoint's length was set", path_),
                "output");
  append_ = true;
  if (std::filesystem::exists(path_) && !regular_file_size(path_)) return;  // a device: as is
  const std::optional<std::uint64_t> size = regular_file_size(path_);
  if (bytes > 0 && (!size || *size < bytes))
    throw Error(fmt::format("'{}' {} but had {} bytes when the checkpoint was written", path_,
                            size ? fmt::format("has {} bytes", *size) : std::string("is missing"),
                            bytes),
                source, kResumeHint);
  cut_to_ = bytes;
}

OutputFile open_output(const std::string& path, bool append, std::string header) {
  return OutputFile(path, append, std::move(header));
}

}  // namespace mesopart
