#include "tether/hw/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace tether::hw {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

speed_t to_speed(int baud, const std::string& path) {
  static const std::pair<int, speed_t> kRates[] = {
      {50, B50}, {75, B75}, {110, B110}, {134, B134}, {150, B150}, {200, B200}, {300, B300},
      {600, B600}, {1200, B1200}, {1800, B1800}, {2400, B2400}, {4800, B4800}, {9600, B9600},
      {19200, B19200}, {38400, B38400}, {57600, B57600}, {115200, B115200}, {230400, B230400},
      {460800, B460800}, {500000, B500000}, {576000, B576000}, {921600, B921600},
      {1000000, B1000000}, {1152000, B1152000}, {1500000, B1500000}, {2000000, B2000000},
      {2500000, B2500000}, {3000000, B3000000}, {3500000, B3500000}, {4000000, B4000000}};
  for (const auto& [rate, speed] : kRates)
    if (rate == baud) return speed;
  throw SerialError("serial port " + path + ": unsupported baud rate " + std::to_string(baud) +
                    " (use a standard rate: 1200, 2400, 4800, 9600, 19200, 38400, 57600, "
                    "115200, ...)");
}

// A hangup or I/O error means the device is gone; anything else is a plain failure.
[[noreturn]] void throw_io(const std::string& path, const char* what, int err) {
  std::string msg = "serial port " + path + ": " + what + " failed: " + errno_text(err);
  if (err == EIO || err == ENXIO || err == ENODEV) throw SerialDisconnected(msg + " (device gone)");
  throw SerialError(msg);
}

}  // namespace

std::unique_ptr<SerialPort> SerialPort::open(const std::string& path, int baud) {
  const speed_t speed = to_speed(baud, path);  // before opening: a bad rate touches nothing
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw SerialError("serial port " + path + ": cannot open: " + errno_text(err) +
                      (err == EACCES ? " (add yourself to the dialout group)" : ""));
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    throw SerialError("serial port " + path + ": not a terminal (tcgetattr: " + errno_text(err) +
                      ")");
  }
  ::cfmakeraw(&tio);  // no echo, no line editing, no CR/LF mapping, 8 data bits
  tio.c_cflag &= ~(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    throw SerialError("serial port " + path + ": cannot set " + std::to_string(baud) +
                      " baud 8N1: " + errno_text(err));
  }
  // VISCA and other RS-232C devices want DTR high; a pty has no modem lines (ignored there).
  int dtr = TIOCM_DTR;
  ::ioctl(fd, TIOCMBIS, &dtr);
  ::tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new SerialPort(fd, path, baud));
}

SerialPort::SerialPort(int fd, std::string path, int baud)
    : fd_(fd), path_(std::move(path)), baud_(baud) {}

SerialPort::~SerialPort() { ::close(fd_); }

void SerialPort::write(const uint8_t* data, size_t n) {
  constexpr int kWriteTimeoutMs = 1000;
  size_t done = 0;
  while (done < n) {
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, kWriteTimeoutMs);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw_io(path_, "poll", errno);
    }
    if (r == 0)
      throw SerialError("serial port " + path_ + ": write timed out after " +
                        std::to_string(kWriteTimeoutMs) + " ms with " + std::to_string(n - done) +
                        " of " + std::to_string(n) + " bytes unsent (flow control stuck?)");
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
      throw SerialDisconnected("serial port " + path_ + ": hangup while writing (device gone)");
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw_io(path_, "write", errno);
    }
    done += static_cast<size_t>(w);
  }
}

size_t SerialPort::read(uint8_t* buf, size_t n, int timeout_ms) {
  if (n == 0) return 0;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
    if (r < 0) {
      if (errno == EINTR) continue;  // a signal: poll again (the timeout restarts, rarely matters)
      throw_io(path_, "poll", errno);
    }
    if (r == 0) return 0;
    // Data that arrived before a hangup is still delivered; the hangup shows on the next read.
    if (!(p.revents & POLLIN) && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
      throw SerialDisconnected("serial port " + path_ + ": hangup (device gone)");
    const ssize_t got = ::read(fd_, buf, n);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw_io(path_, "read", errno);
    }
    if (got == 0) throw SerialDisconnected("serial port " + path_ + ": end of file (device gone)");
    return static_cast<size_t>(got);
  }
}

void SerialPort::drain_input() { ::tcflush(fd_, TCIFLUSH); }

}  // namespace tether::hw
