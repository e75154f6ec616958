// RowFile: a text file written a whole row at a time (CSV sinks, command logs). Each row goes
// to the OS as it is written unless buffered, so a crash or SIGKILL loses none; a write that
// fails (a full disk) is cut back to the last whole row and reported with the path and errno.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tether::sinks {

class RowFile {
 public:
  RowFile() = default;
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;
  ~RowFile() {
    if (fd_ >= 0) ::close(fd_);
  }

  /// Creates or truncates `path`; `what` names the file in errors ("target CSV").
  void open(const std::string& path, const std::string& what, bool buffered) {
    path_ = path;
    what_ = what;
    buffered_ = buffered;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error("cannot write " + what + " '" + path + "': " + std::strerror(errno) +
                               "; check that its folder exists and is writable");
  }
  bool is_open() const { return fd_ >= 0; }

  void write(std::string_view row) {
    pending_.append(row);
    if (!buffered_ || pending_.size() >= kBlock) flush();
  }

  /// Hands what is pending to the OS. On a failed or short write the file is cut back to the
  /// rows written whole before, and the error names the file and the reason.
  void flush() {
    size_t done = 0;
    while (done < pending_.size()) {
      const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int err = n < 0 ? errno : ENOSPC;
        if (::ftruncate(fd_, static_cast<off_t>(written_)) == 0)
          ::lseek(fd_, static_cast<off_t>(written_), SEEK_SET);
        pending_.clear();
        throw std::runtime_error("write to " + what_ + " '" + path_ + "' failed at byte " +
                                 std::to_string(written_) + ": " + std::strerror(err) +
                                 (err == ENOSPC || err == EFBIG ? " (disk full?)" : "") +
                                 "; the rows before it are in the file");
      }
      done += static_cast<size_t>(n);
    }
    written_ += pending_.size();
    pending_.clear();
  }

  void close() {
    if (fd_ < 0) return;
    try {
      flush();
    } catch (...) {
      ::close(fd_);
      fd_ = -1;
      throw;
    }
    const int r = ::close(fd_);
    fd_ = -1;
    if (r != 0)
      throw std::runtime_error("closing " + what_ + " '" + path_ + "' failed: " +
                               std::strerror(errno));
  }

 private:
  static constexpr size_t kBlock = 64 * 1024;
  int fd_ = -1;
  std::string path_, what_, pending_;
  bool buffered_ = false;
  size_t written_ = 0;  // bytes of whole rows in the file
};

}  // namespace tether::sinks
