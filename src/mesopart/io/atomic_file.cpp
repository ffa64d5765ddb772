#include "mesopart/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

std::string errno_text(int error_number) {
  return std::strerror(error_number);
}

/// Closes the descriptor and deletes the temp file unless `release` was called: every early
/// exit (error or exception) cleans up without a goto ladder.
class TempFile {
 public:
  TempFile(std::string temp_path, int fd) : path_(std::move(temp_path)), fd_(fd) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    close_fd();
    if (!released_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  /// Closes the descriptor and returns errno of a failed close (0 if it went well).
  int close_fd() {
    if (fd_ < 0) return 0;
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0 ? 0 : errno;
  }
  void release() { released_ = true; }

 private:
  std::string path_;
  int fd_;
  bool released_ = false;
};

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string temp_path = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  const int fd = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error(fmt::format("cannot create temp file '{}': {}", temp_path, errno_text(errno)), path,
                "check that the directory exists and is writable");
  TempFile temp(temp_path, fd);

  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(temp.fd(), bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("cannot write '{}': {}", temp_path, errno_text(errno)), path,
                  "the disk may be full");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(temp.fd()) != 0)
    throw Error(fmt::format("cannot flush '{}' to disk: {}", temp_path, errno_text(errno)), path);
  if (const int close_error = temp.close_fd(); close_error != 0)
    throw Error(fmt::format("cannot close '{}': {}", temp_path, errno_text(close_error)), path);
  if (std::rename(temp_path.c_str(), path.c_str()) != 0)
    throw Error(fmt::format("cannot rename '{}' to '{}': {}", temp_path, path, errno_text(errno)),
                path);
  temp.release();

  // Make the rename itself durable. A failure here cannot undo the (already visible) new file,
  // and some file systems refuse fsync on directories, so it is best effort.
  const int dir_fd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace mesopart
