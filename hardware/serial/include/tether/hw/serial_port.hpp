// A serial line for the drivers: termios raw 8N1, no flow control, O_NOCTTY, non-blocking I/O
// paced with poll(), so that a device that stops answering is a timeout and a device that goes
// away (USB adapter unplugged, pty master closed) is SerialDisconnected, never a hang.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace tether::hw {

/// Opening, configuring or writing the line failed; the message names the path and errno text.
struct SerialError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The device went away: hangup, EIO, or end of file on read.
struct SerialDisconnected : SerialError {
  using SerialError::SerialError;
};

class SerialPort {
 public:
  /// Opens `path` at `baud` (one of the standard termios rates, 50 .. 4000000). Throws
  /// SerialError naming the path and the errno text, or the unsupported baud rate.
  static std::unique_ptr<SerialPort> open(const std::string& path, int baud);

  /// Writes all `n` bytes, waiting for writability up to a second at a time; throws
  /// SerialError (SerialDisconnected on hangup/EIO) when the line takes none of them.
  void write(const uint8_t* data, size_t n);

  /// Waits up to `timeout_ms` for at least one byte and reads what is there (up to `n`).
  /// Returns 0 on timeout; throws SerialDisconnected on POLLHUP, EIO or a 0-byte read.
  size_t read(uint8_t* buf, size_t n, int timeout_ms);

  /// Discards bytes received but not read yet (tcflush TCIFLUSH).
  void drain_input();

  const std::string& path() const { return path_; }
  int baud() const { return baud_; }

  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

 private:
  SerialPort(int fd, std::string path, int baud);
  int fd_;
  std::string path_;
  int baud_;
};

}  // namespace tether::hw
