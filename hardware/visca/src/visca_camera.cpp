#include "tether/hw/visca_camera.hpp"

#include <chrono>

namespace tether::hw::visca {
namespace {

using Clock = std::chrono::steady_clock;

int ms_left(Clock::time_point deadline) {
  const auto d = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return d.count() > 0 ? static_cast<int>(d.count()) : 0;
}

}  // namespace

ViscaCamera::ViscaCamera(const std::string& path, int baud, int address, int timeout_ms)
    : ViscaCamera(SerialPort::open(path, baud), address, timeout_ms) {}

ViscaCamera::ViscaCamera(std::unique_ptr<SerialPort> port, int address, int timeout_ms)
    : port_(std::move(port)), address_(address), timeout_ms_(timeout_ms) {
  if (address < 1 || address > 7)
    throw ViscaError("VISCA camera on " + port_->path() + ": address " + std::to_string(address) +
                     " is not 1..7");
}

std::string ViscaCamera::last_reply() const { return last_.empty() ? "none" : hex(last_); }

void ViscaCamera::fail(const std::string& what) const {
  throw ViscaError("VISCA camera " + std::to_string(address_) + " on " + port_->path() + ": " +
                   what + " (last reply: " + last_reply() + ")");
}

std::optional<Reply> ViscaCamera::read_reply(int timeout_ms, const std::string& waiting_for) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    try {
      if (auto r = reader_.next()) {
        last_ = r->raw;
        return r;
      }
    } catch (const ViscaFramingError& e) {
      last_ = e.bytes;
      fail(std::string(e.what()) + " while waiting for " + waiting_for);
    }
    const int left = ms_left(deadline);
    if (left == 0) return std::nullopt;
    uint8_t buf[64];
    size_t n = 0;
    try {
      n = port_->read(buf, sizeof buf, left);
    } catch (const SerialDisconnected& e) {
      fail(std::string("disconnected while waiting for ") + waiting_for + ": " + e.what());
    } catch (const SerialError& e) {
      fail(e.what());
    }
    reader_.push(buf, n);
  }
}

void ViscaCamera::send_packet(const Bytes& packet, const std::string& name) {
  try {
    port_->write(packet.data(), packet.size());
  } catch (const SerialDisconnected& e) {
    fail("disconnected while sending " + name + " [" + hex(packet) + "]: " + e.what());
  } catch (const SerialError& e) {
    fail("sending " + name + " [" + hex(packet) + "]: " + e.what());
  }
}

void ViscaCamera::initialize() {
  port_->drain_input();
  reader_.clear();
  send_packet(address_set(), "AddressSet");
  for (;;) {
    auto r = read_reply(timeout_ms_, "the AddressSet reply (88 30 0n FF)");
    if (!r)
      fail("no reply to AddressSet (88 30 01 FF) within " + std::to_string(timeout_ms_) +
           " ms: is the camera powered, the cable a VISCA (crossed) cable, the baud rate 9600?");
    if (r->kind == ReplyKind::NetworkChange) continue;
    if (r->kind != ReplyKind::AddressSet)
      fail("unexpected reply [" + hex(r->raw) + "] to AddressSet");
    const int cameras = r->next_address - 1;
    if (address_ > cameras)
      fail("address " + std::to_string(address_) + " requested but the chain has " +
           std::to_string(cameras) + " camera(s)");
    break;
  }
  send_packet(if_clear_broadcast(), "IF_Clear");
  for (;;) {
    auto r = read_reply(timeout_ms_, "the IF_Clear reply (88 01 00 01 FF)");
    if (!r)
      fail("no reply to IF_Clear (88 01 00 01 FF) within " + std::to_string(timeout_ms_) + " ms");
    if (r->kind == ReplyKind::IfClear) break;
    if (r->kind != ReplyKind::NetworkChange && r->kind != ReplyKind::Completion)
      fail("unexpected reply [" + hex(r->raw) + "] to IF_Clear");
  }
}

int ViscaCamera::command(const Bytes& packet, const std::string& name, bool wait_done,
                         int done_timeout_ms) {
  const std::string what = name + " [" + hex(packet) + "]";
  for (int attempt = 0;; ++attempt) {
    send_packet(packet, name);
    int socket = -1;  // -1: waiting; -2: cancelled both sockets, send again
    while (socket == -1) {
      auto r = read_reply(timeout_ms_, "the acknowledge of " + what);
      if (!r) fail("no acknowledge to " + what + " within " + std::to_string(timeout_ms_) + " ms");
      if (r->address != address_ && r->kind != ReplyKind::NetworkChange)
        fail("reply [" + hex(r->raw) + "] from camera " + std::to_string(r->address) +
             " while waiting for camera " + std::to_string(address_));
      switch (r->kind) {
        case ReplyKind::Ack:
          socket = r->socket;
          break;
        case ReplyKind::Completion:  // an earlier command finishing (or one done at once)
          if (r->socket == 0) socket = 0;
          break;
        case ReplyKind::Error:
          if (r->error == 0x03 && attempt == 0) {
            // Both sockets busy with earlier moves: cancel them and send this one again.
            for (int s = 1; s <= 2; ++s) {
              const Bytes c = command_cancel(address_, s);
              send_packet(c, "Cancel");
              read_reply(timeout_ms_, "the reply to Cancel [" + hex(c) + "]");
            }
            socket = -2;
            break;
          }
          if (r->error == 0x04) break;  // the cancelled earlier command
          throw ViscaCommandError(
              "VISCA camera " + std::to_string(address_) + " on " + port_->path() + ": " + what +
                  " refused: " + error_name(r->error) + " (reply " + hex(r->raw) + ")",
              r->error);
        case ReplyKind::NetworkChange:
          break;
        default:
          fail("unexpected reply [" + hex(r->raw) + "] to " + what);
      }
    }
    if (socket == -2) continue;
    if (wait_done && socket > 0) {
      const int t = done_timeout_ms > 0 ? done_timeout_ms : timeout_ms_;
      for (;;) {
        auto r = read_reply(t, "the completion of " + what);
        if (!r) fail("no completion of " + what + " within " + std::to_string(t) + " ms");
        if (r->kind == ReplyKind::Completion && r->socket == socket) break;
        if (r->kind == ReplyKind::Error && r->socket == socket)
          throw ViscaCommandError(
              "VISCA camera " + std::to_string(address_) + " on " + port_->path() + ": " + what +
                  " failed: " + error_name(r->error) + " (reply " + hex(r->raw) + ")",
              r->error);
      }
    }
    return socket;
  }
}

Reply ViscaCamera::inquire(const Bytes& q, const std::string& name) {
  const std::string what = name + " [" + hex(q) + "]";
  send_packet(q, name);
  for (;;) {
    auto r = read_reply(timeout_ms_, "the answer to " + what);
    if (!r) fail("no answer to " + what + " within " + std::to_string(timeout_ms_) + " ms");
    if (r->kind == ReplyKind::Inquiry) return *r;
    if (r->kind == ReplyKind::Error)
      throw ViscaCommandError("VISCA camera " + std::to_string(address_) + " on " + port_->path() +
                                  ": " + what + " refused: " + error_name(r->error) + " (reply " +
                                  hex(r->raw) + ")",
                              r->error);
    // Completions of earlier moves arrive in between: skip them.
  }
}

PanTiltCounts ViscaCamera::pan_tilt_position() {
  const Reply r = inquire(pan_tilt_position_inquiry(address_), "Pan-tiltPosInq");
  try {
    return decode_pan_tilt_position(r);
  } catch (const ViscaFramingError& e) {
    fail(e.what());
  }
}

int ViscaCamera::zoom_position() {
  const Reply r = inquire(zoom_position_inquiry(address_), "ZoomPosInq");
  try {
    return decode_zoom_position(r);
  } catch (const ViscaFramingError& e) {
    fail(e.what());
  }
}

}  // namespace tether::hw::visca
