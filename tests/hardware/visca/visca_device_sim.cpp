#include "visca_device_sim.hpp"

#include <algorithm>
#include <cmath>

namespace tether_test {
namespace {

constexpr double kPanCountsPerDegree = 8.8, kTiltCountsPerDegree = 12.0;  // FC90h = -100 deg ...
constexpr double kPanMax = 880, kTiltMax = 300;
constexpr double kZoomTele = 0x3FF, kZoomFullRangeS = 2.0;

double pan_counts_per_s(int vv) { return vv * (80.0 / 24) * kPanCountsPerDegree; }
double tilt_counts_per_s(int ww) { return ww * 2.5 * kTiltCountsPerDegree; }

// Four bytes 0p 0q 0r 0s, a signed 16-bit value; false when a byte is not 0x.
bool nibbles(const std::vector<uint8_t>& p, size_t at, int& out) {
  uint16_t u = 0;
  for (size_t i = at; i < at + 4; ++i) {
    if (p[i] > 0x0F) return false;
    u = static_cast<uint16_t>((u << 4) | p[i]);
  }
  out = static_cast<int16_t>(u);
  return true;
}

void put(std::vector<uint8_t>& b, int v) {
  const uint16_t u = static_cast<uint16_t>(static_cast<int16_t>(v));
  for (int s = 12; s >= 0; s -= 4) b.push_back(static_cast<uint8_t>((u >> s) & 0xF));
}

// One axis toward its goal at `speed`; true when there.
bool approach(double& x, double goal, double speed, double dt) {
  const double step = speed * dt;
  if (std::abs(goal - x) <= step) {
    x = goal;
    return true;
  }
  x += goal > x ? step : -step;
  return false;
}

}  // namespace

ViscaDeviceSim::State ViscaDeviceSim::state() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return s_;
}

void ViscaDeviceSim::set_position(double pan, double tilt) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  s_.pan = pan, s_.tilt = tilt;
}

void ViscaDeviceSim::set_busy(bool busy) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  busy_knob_ = busy;
}

void ViscaDeviceSim::on_bytes(const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    pending_.push_back(data[i]);
    if (data[i] == 0xFF) {
      handle(pending_);
      pending_.clear();
    } else if (pending_.size() >= 16) {
      // No terminator within 16 bytes: a message length error, the rest is dropped.
      if (s_.address) send({reply_header(), 0x60, 0x01, 0xFF});
      pending_.clear();
    }
  }
}

void ViscaDeviceSim::handle(const Bytes& p) {
  if (p.size() < 3 || !(p[0] & 0x80)) return;  // not a packet: a camera ignores it
  if (p[0] == 0x88) {                          // broadcast
    if (p.size() == 4 && p[1] == 0x30 && p[2] >= 1 && p[2] <= 7) {
      s_.address = p[2];
      send({0x88, 0x30, static_cast<uint8_t>(p[2] + 1), 0xFF});  // on to the next camera
    } else if (p == Bytes{0x88, 0x01, 0x00, 0x01, 0xFF}) {
      move_.reset(), zoom_move_.reset();
      socket_busy_[1] = socket_busy_[2] = false;
      s_.pan_vel = s_.tilt_vel = 0;
      send(p);  // the broadcast comes back round the chain
    }
    return;
  }
  if (s_.address == 0 || (p[0] & 0x0F) != s_.address) return;  // not for this camera
  handle_command(p);
}

std::optional<int> ViscaDeviceSim::take_socket() {
  if (busy_knob_) return std::nullopt;
  for (int s = 1; s <= 2; ++s)
    if (!socket_busy_[s]) {
      socket_busy_[s] = true;
      return s;
    }
  return std::nullopt;
}

void ViscaDeviceSim::complete(int socket) {
  socket_busy_[socket] = false;
  send({reply_header(), static_cast<uint8_t>(0x50 | socket), 0xFF});
}

void ViscaDeviceSim::ack_and_complete_now() {
  const auto s = take_socket();
  if (!s) {
    send({reply_header(), 0x60, 0x03, 0xFF});
    return;
  }
  send({reply_header(), static_cast<uint8_t>(0x40 | *s), 0xFF});
  complete(*s);
}

void ViscaDeviceSim::handle_command(const Bytes& p) {
  const size_t n = p.size();
  const uint8_t z = reply_header();
  // Inquiries: answered at once, no acknowledge.
  if (n == 5 && p[1] == 0x09 && p[2] == 0x06 && p[3] == 0x12) {
    Bytes r{z, 0x50};
    put(r, static_cast<int>(std::lround(s_.pan)));
    put(r, static_cast<int>(std::lround(s_.tilt)));
    r.push_back(0xFF);
    send(r);
    return;
  }
  if (n == 5 && p[1] == 0x09 && p[2] == 0x04 && p[3] == 0x47) {
    Bytes r{z, 0x50};
    put(r, static_cast<int>(std::lround(s_.zoom)));
    r.push_back(0xFF);
    send(r);
    return;
  }
  // Cancel 8x 2p FF.
  if (n == 3 && (p[1] & 0xF0) == 0x20 && (p[1] & 0x0F) >= 1 && (p[1] & 0x0F) <= 2) {
    const int s = p[1] & 0x0F;
    busy_knob_ = false;
    if (!socket_busy_[s]) {
      send({z, static_cast<uint8_t>(0x60 | s), 0x05, 0xFF});
      return;
    }
    socket_busy_[s] = false;
    if (move_ && move_->socket == s) move_.reset();
    if (zoom_move_ && zoom_move_->socket == s) zoom_move_.reset();
    send({z, static_cast<uint8_t>(0x60 | s), 0x04, 0xFF});
    return;
  }
  // IF_Clear addressed.
  if (p == Bytes{p[0], 0x01, 0x00, 0x01, 0xFF}) {
    move_.reset(), zoom_move_.reset();
    socket_busy_[1] = socket_busy_[2] = false;
    send({z, 0x50, 0xFF});
    return;
  }
  const bool pan_tilt = n >= 5 && p[1] == 0x01 && p[2] == 0x06;
  const bool zoom = n >= 6 && p[1] == 0x01 && p[2] == 0x04 && (p[3] == 0x07 || p[3] == 0x47);
  if (pan_tilt && s_.resetting) {
    // The mechanism is re-initialising: nothing else moves it meanwhile.
    send({z, 0x60, 0x41, 0xFF});
    return;
  }
  if (pan_tilt && p[3] == 0x01 && n == 9) {  // Pan-tiltDrive VV WW 0a 0b
    const int vv = p[4], ww = p[5], a = p[6], b = p[7];
    if (vv < 1 || vv > 0x18 || ww < 1 || ww > 0x14 || a < 1 || a > 3 || b < 1 || b > 3) {
      syntax_error();
      return;
    }
    if (move_) complete(move_->socket), move_.reset();  // a drive replaces a move
    s_.pan_vel = a == 1 ? -pan_counts_per_s(vv) : a == 2 ? pan_counts_per_s(vv) : 0;
    s_.tilt_vel = b == 1 ? tilt_counts_per_s(ww) : b == 2 ? -tilt_counts_per_s(ww) : 0;
    ack_and_complete_now();
    return;
  }
  if (pan_tilt && (p[3] == 0x02 || p[3] == 0x03) && n == 15) {  // Absolute/Relative
    const int vv = p[4], ww = p[5];
    int pan = 0, tilt = 0;
    if (vv < 1 || vv > 0x18 || ww < 1 || ww > 0x14 || !nibbles(p, 6, pan) ||
        !nibbles(p, 10, tilt)) {
      syntax_error();
      return;
    }
    double pan_goal = pan, tilt_goal = tilt;
    if (p[3] == 0x03) {
      pan_goal = std::clamp(std::round(s_.pan) + pan, -kPanMax, kPanMax);
      tilt_goal = std::clamp(std::round(s_.tilt) + tilt, -kTiltMax, kTiltMax);
    } else if (std::abs(pan) > kPanMax || std::abs(tilt) > kTiltMax) {
      syntax_error();  // "illegal command parameters"
      return;
    }
    if (move_) complete(move_->socket), move_.reset();
    const auto s = take_socket();
    if (!s) {
      send({z, 0x60, 0x03, 0xFF});
      return;
    }
    s_.pan_vel = s_.tilt_vel = 0;
    move_ = Move{pan_goal, tilt_goal, pan_counts_per_s(vv), tilt_counts_per_s(ww), *s};
    send({z, static_cast<uint8_t>(0x40 | *s), 0xFF});
    return;
  }
  if (pan_tilt && (p[3] == 0x04 || p[3] == 0x05) && n == 5) {  // Home, Reset
    if (move_) complete(move_->socket), move_.reset();
    const auto s = take_socket();
    if (!s) {
      send({z, 0x60, 0x03, 0xFF});
      return;
    }
    s_.pan_vel = s_.tilt_vel = 0;
    s_.resetting = p[3] == 0x05;
    move_ = Move{0, 0, pan_counts_per_s(0x18), tilt_counts_per_s(0x14), *s,
                 s_.resetting ? 1.5 : 0.0};
    send({z, static_cast<uint8_t>(0x40 | *s), 0xFF});
    return;
  }
  if (zoom && p[3] == 0x07 && n == 6) {  // Stop, Tele/Wide (standard or variable 2..7)
    const int c = p[4];
    const double full = kZoomTele / kZoomFullRangeS;
    if (c == 0x00) {
      zoom_move_.reset();
    } else if (c == 0x02 || c == 0x03) {
      zoom_move_ = ZoomMove{c == 0x02 ? kZoomTele : 0.0, full * 0.5, 0};
    } else if ((c & 0xF0) == 0x20 || (c & 0xF0) == 0x30) {
      const int speed = c & 0x0F;
      if (speed < 2 || speed > 7) {
        syntax_error();
        return;
      }
      zoom_move_ = ZoomMove{(c & 0xF0) == 0x20 ? kZoomTele : 0.0, full * speed / 7.0, 0};
    } else {
      syntax_error();
      return;
    }
    ack_and_complete_now();
    return;
  }
  if (zoom && p[3] == 0x47 && n == 9) {  // Zoom Direct 0p 0q 0r 0s
    int pos = 0;
    if (!nibbles(p, 4, pos) || pos < 0 || pos > kZoomTele) {
      syntax_error();
      return;
    }
    if (zoom_move_ && zoom_move_->socket) complete(zoom_move_->socket);
    const auto s = take_socket();
    if (!s) {
      send({z, 0x60, 0x03, 0xFF});
      return;
    }
    zoom_move_ = ZoomMove{static_cast<double>(pos), kZoomTele / kZoomFullRangeS, *s};
    send({z, static_cast<uint8_t>(0x40 | *s), 0xFF});
    return;
  }
  syntax_error();
}

void ViscaDeviceSim::on_tick(double dt) {
  if (move_) {
    const bool p = approach(s_.pan, move_->pan_goal, move_->pan_speed, dt);
    const bool t = approach(s_.tilt, move_->tilt_goal, move_->tilt_speed, dt);
    move_->busy_s -= dt;
    if (p && t && move_->busy_s <= 0) {
      const int socket = move_->socket;
      move_.reset();
      s_.resetting = false;
      complete(socket);
    }
  } else {
    // Driving: the mechanism stops itself at its limits.
    s_.pan = std::clamp(s_.pan + s_.pan_vel * dt, -kPanMax, kPanMax);
    s_.tilt = std::clamp(s_.tilt + s_.tilt_vel * dt, -kTiltMax, kTiltMax);
  }
  if (zoom_move_ && approach(s_.zoom, zoom_move_->goal, zoom_move_->speed, dt)) {
    const int socket = zoom_move_->socket;
    zoom_move_.reset();
    if (socket) complete(socket);
  }
}

}  // namespace tether_test
