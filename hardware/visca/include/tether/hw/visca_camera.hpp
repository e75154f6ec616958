// A VISCA camera on a serial line: sends visca.hpp packets and waits for their replies with a
// timeout, so that a camera that stops answering, garbles its replies or is unplugged is an
// error naming the port and the last reply, never a hang.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "tether/hw/serial_port.hpp"
#include "tether/hw/visca.hpp"

namespace tether::hw::visca {

/// Any failure talking to the camera; what() names the port, the command and the last reply.
struct ViscaError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// The camera answered with an error packet (z0 6y ee FF); `code` is ee.
struct ViscaCommandError : ViscaError {
  uint8_t code;
  ViscaCommandError(const std::string& what, uint8_t c) : ViscaError(what), code(c) {}
};

class ViscaCamera {
 public:
  /// Opens the port (SerialError naming the path on failure); talks to nothing yet.
  ViscaCamera(const std::string& path, int baud, int address, int timeout_ms);
  /// Uses a port opened elsewhere.
  ViscaCamera(std::unique_ptr<SerialPort> port, int address, int timeout_ms);

  /// Address set broadcast (the camera must be on the chain at `address`) and IF_Clear.
  void initialize();
  /// Sends a command and waits for its acknowledge; with wait_done also for its completion
  /// (up to done_timeout_ms). Returns the socket. On buffer full it cancels both sockets and
  /// tries once more. Error replies throw ViscaCommandError with the error's name.
  int command(const Bytes& packet, const std::string& name, bool wait_done = false,
              int done_timeout_ms = 0);
  PanTiltCounts pan_tilt_position();
  int zoom_position();

  int address() const { return address_; }
  const std::string& path() const { return port_->path(); }
  /// The last packet received, "none" before any ("90 41 FF").
  std::string last_reply() const;

 private:
  /// The next reply within timeout_ms, skipping completions of earlier commands; nullopt on
  /// timeout. Framing errors and disconnects throw ViscaError.
  std::optional<Reply> read_reply(int timeout_ms, const std::string& waiting_for);
  void send_packet(const Bytes& packet, const std::string& name);
  /// Sends an inquiry and returns its answer (errors throw).
  Reply inquire(const Bytes& packet, const std::string& name);
  [[noreturn]] void fail(const std::string& what) const;

  std::unique_ptr<SerialPort> port_;
  int address_;
  int timeout_ms_;
  ReplyReader reader_;
  Bytes last_;
};

}  // namespace tether::hw::visca
