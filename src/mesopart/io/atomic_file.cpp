#include "mesopart/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

constexpr std::string_view kTempInfix = ".tmp.";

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
  const std::string temp_path = temp_path_for(path, static_cast<long>(::getpid()));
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

namespace {

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// `name` is `pattern` with each "{step}" / "{sample}" in it replaced by a number.
bool matches_pattern(std::string_view name, std::string_view pattern) {
  std::size_t at = std::string_view::npos, key_size = 0;
  for (const std::string_view key : {std::string_view("{step}"), std::string_view("{sample}")})
    if (const auto k = pattern.find(key); k < at) {
      at = k;
      key_size = key.size();
    }
  if (at == std::string_view::npos) return name == pattern;
  const std::string_view prefix = pattern.substr(0, at), rest = pattern.substr(at + key_size);
  if (!name.starts_with(prefix)) return false;
  // The number is one digit or more, up to where the rest of the pattern matches.
  for (std::size_t end = prefix.size() + 1; end <= name.size(); ++end) {
    if (!all_digits(name.substr(prefix.size(), end - prefix.size()))) break;
    if (matches_pattern(name.substr(end), rest)) return true;
  }
  return false;
}

/// Whether process `pid` exists (kill with signal 0 sends nothing; EPERM: it exists, not ours).
bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

std::string temp_path_for(const std::string& path, long pid) {
  return fmt::format("{}{}{}", path, kTempInfix, pid);
}

std::vector<StaleTempFile> remove_stale_temp_files(const std::string& target) {
  const std::string dir = directory_of(target);
  const auto slash = target.find_last_of('/');
  const std::string pattern = slash == std::string::npos ? target : target.substr(slash + 1);
  std::vector<StaleTempFile> removed;
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) return removed;  // no directory yet: nothing was left in it
  const long self = static_cast<long>(::getpid());
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    const auto infix = name.rfind(kTempInfix);
    if (infix == std::string::npos) continue;
    const std::string_view pid_text = std::string_view(name).substr(infix + kTempInfix.size());
    if (!all_digits(pid_text) || pid_text.size() > 9) continue;
    if (!matches_pattern(std::string_view(name).substr(0, infix), pattern)) continue;
    const long pid = std::stol(std::string(pid_text));
    // Our own pid is stale too: this process has written nothing yet, so the file is from an
    // earlier process that had the same pid (pids repeat, in containers often exactly).
    if (pid != self && process_alive(pid)) continue;
    std::error_code remove_error;
    if (std::filesystem::remove(entry.path(), remove_error))
      removed.push_back({entry.path().string(), pid});
  }
  std::sort(removed.begin(), removed.end(),
            [](const StaleTempFile& a, const StaleTempFile& b) { return a.path < b.path; });
  return removed;
}

}  // namespace mesopart
