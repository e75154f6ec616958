#include "tether/hw/visca.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tether::hw::visca {
namespace {

uint8_t header(int address) {
  if (address < 1 || address > 7)
    throw ViscaRangeError("VISCA camera address " + std::to_string(address) + " is not 1..7");
  return static_cast<uint8_t>(0x80 | address);
}

void check(int v, int lo, int hi, const char* what) {
  if (v < lo || v > hi)
    throw ViscaRangeError(std::string("VISCA ") + what + " " + std::to_string(v) + " is outside " +
                          std::to_string(lo) + ".." + std::to_string(hi));
}

// A signed 16-bit value as four bytes 0p 0q 0r 0s, most significant nibble first.
void put_nibbles(Bytes& b, int value) {
  const uint16_t u = static_cast<uint16_t>(static_cast<int16_t>(value));
  for (int shift = 12; shift >= 0; shift -= 4)
    b.push_back(static_cast<uint8_t>((u >> shift) & 0x0F));
}

int get_nibbles(const Bytes& d, size_t at) {
  uint16_t u = 0;
  for (size_t i = 0; i < 4; ++i) u = static_cast<uint16_t>((u << 4) | (d[at + i] & 0x0F));
  return static_cast<int16_t>(u);
}

Bytes position(uint8_t kind, int address, int pan_speed, int tilt_speed, int pan, int tilt) {
  check(pan_speed, 1, kPanSpeedMax, "pan speed");
  check(tilt_speed, 1, kTiltSpeedMax, "tilt speed");
  if (kind == 0x02) {
    check(pan, kPanMinCounts, kPanMaxCounts, "pan position");
    check(tilt, kTiltMinCounts, kTiltMaxCounts, "tilt position");
  } else {
    check(pan, 2 * kPanMinCounts, 2 * kPanMaxCounts, "relative pan");
    check(tilt, 2 * kTiltMinCounts, 2 * kTiltMaxCounts, "relative tilt");
  }
  Bytes b{header(address),
          0x01,
          0x06,
          kind,
          static_cast<uint8_t>(pan_speed),
          static_cast<uint8_t>(tilt_speed)};
  put_nibbles(b, pan);
  put_nibbles(b, tilt);
  b.push_back(0xFF);
  return b;
}

int speed_for(double deg_per_s, double step, int max_step) {
  const int n = static_cast<int>(std::lround(std::abs(deg_per_s) / step));
  return std::clamp(n, 0, max_step);
}

}  // namespace

Bytes address_set() { return {0x88, 0x30, 0x01, 0xFF}; }
Bytes if_clear_broadcast() { return {0x88, 0x01, 0x00, 0x01, 0xFF}; }
Bytes if_clear(int address) { return {header(address), 0x01, 0x00, 0x01, 0xFF}; }

Bytes command_cancel(int address, int socket) {
  check(socket, 1, 2, "socket");
  return {header(address), static_cast<uint8_t>(0x20 | socket), 0xFF};
}

Bytes pan_tilt_drive(int address, PanDir pan, TiltDir tilt, int pan_speed, int tilt_speed) {
  check(pan_speed, 1, kPanSpeedMax, "pan speed");
  check(tilt_speed, 1, kTiltSpeedMax, "tilt speed");
  return {header(address),
          0x01,
          0x06,
          0x01,
          static_cast<uint8_t>(pan_speed),
          static_cast<uint8_t>(tilt_speed),
          static_cast<uint8_t>(pan),
          static_cast<uint8_t>(tilt),
          0xFF};
}

Bytes pan_tilt_stop(int address) {
  return pan_tilt_drive(address, PanDir::Stop, TiltDir::Stop, 1, 1);
}

Bytes pan_tilt_absolute(int address, int pan_speed, int tilt_speed, int pan, int tilt) {
  return position(0x02, address, pan_speed, tilt_speed, pan, tilt);
}
Bytes pan_tilt_relative(int address, int pan_speed, int tilt_speed, int pan, int tilt) {
  return position(0x03, address, pan_speed, tilt_speed, pan, tilt);
}
Bytes pan_tilt_home(int address) { return {header(address), 0x01, 0x06, 0x04, 0xFF}; }
Bytes pan_tilt_reset(int address) { return {header(address), 0x01, 0x06, 0x05, 0xFF}; }

Bytes zoom_stop(int address) { return {header(address), 0x01, 0x04, 0x07, 0x00, 0xFF}; }
Bytes zoom_tele(int address, std::optional<int> speed) {
  if (speed) check(*speed, 2, 7, "zoom speed");
  return {
      header(address), 0x01, 0x04, 0x07, static_cast<uint8_t>(speed ? 0x20 | *speed : 0x02), 0xFF};
}
Bytes zoom_wide(int address, std::optional<int> speed) {
  if (speed) check(*speed, 2, 7, "zoom speed");
  return {
      header(address), 0x01, 0x04, 0x07, static_cast<uint8_t>(speed ? 0x30 | *speed : 0x03), 0xFF};
}
Bytes zoom_direct(int address, int pos) {
  check(pos, 0, kZoomMax, "zoom position");
  Bytes b{header(address), 0x01, 0x04, 0x47};
  put_nibbles(b, pos);
  b.push_back(0xFF);
  return b;
}
Bytes pan_tilt_position_inquiry(int address) { return {header(address), 0x09, 0x06, 0x12, 0xFF}; }
Bytes zoom_position_inquiry(int address) { return {header(address), 0x09, 0x04, 0x47, 0xFF}; }

int pan_counts_from_deg(double deg) {
  if (!std::isfinite(deg)) throw ViscaRangeError("VISCA pan angle is not finite");
  return std::clamp(static_cast<int>(std::lround(deg * kPanCountsPerDeg)), kPanMinCounts,
                    kPanMaxCounts);
}
int tilt_counts_from_deg(double deg) {
  if (!std::isfinite(deg)) throw ViscaRangeError("VISCA tilt angle is not finite");
  return std::clamp(static_cast<int>(std::lround(deg * kTiltCountsPerDeg)), kTiltMinCounts,
                    kTiltMaxCounts);
}
int pan_speed_for(double deg_per_s, int max_step) {
  return speed_for(deg_per_s, kPanDegPerSpeed, std::min(max_step, kPanSpeedMax));
}
int tilt_speed_for(double deg_per_s, int max_step) {
  return speed_for(deg_per_s, kTiltDegPerSpeed, std::min(max_step, kTiltSpeedMax));
}

std::string error_name(uint8_t code) {
  switch (code) {
    case 0x01:
      return "message length error";
    case 0x02:
      return "syntax error";
    case 0x03:
      return "command buffer full";
    case 0x04:
      return "command cancelled";
    case 0x05:
      return "no socket (to be cancelled)";
    case 0x41:
      return "command not executable";
    default: {
      char s[16];
      std::snprintf(s, sizeof s, "error 0x%02X", code);
      return s;
    }
  }
}

std::string hex(const Bytes& b) {
  std::string s;
  char t[4];
  for (size_t i = 0; i < b.size(); ++i) {
    std::snprintf(t, sizeof t, i ? " %02X" : "%02X", b[i]);
    s += t;
  }
  return s;
}

Reply parse_reply(const Bytes& p) {
  auto bad = [&p](const std::string& why) {
    return ViscaFramingError("VISCA reply [" + hex(p) + "]: " + why, p);
  };
  if (p.size() < 3) throw bad("too short (a reply is a header, at least one byte and FF)");
  if (p.size() > kMaxPacket) throw bad("longer than 16 bytes");
  if (!(p[0] & 0x80)) throw bad("first byte is not a header (bit 7 clear)");
  if (p.back() != 0xFF) throw bad("does not end with FF");
  for (size_t i = 1; i + 1 < p.size(); ++i)
    if (p[i] & 0x80) throw bad("byte " + std::to_string(i) + " has bit 7 set inside a packet");
  Reply r;
  r.raw = p;
  if (p[0] == 0x88) {  // a broadcast that came back round the chain
    if (p.size() == 4 && p[1] == 0x30 && p[2] >= 1 && p[2] <= 8) {
      r.kind = ReplyKind::AddressSet;
      r.next_address = p[2];
      return r;
    }
    if (p == Bytes{0x88, 0x01, 0x00, 0x01, 0xFF}) {
      r.kind = ReplyKind::IfClear;
      return r;
    }
    throw bad("unknown broadcast reply");
  }
  // Replies go to the controller (receiver 0) from a camera 1..7.
  r.address = (p[0] >> 4) & 0x07;
  if ((p[0] & 0x0F) != 0 || r.address == 0)
    throw bad("header is not a camera's reply to the controller (z0)");
  const uint8_t type = p[1] & 0xF0;
  r.socket = p[1] & 0x0F;
  if (p.size() == 3 && p[1] == 0x38) {
    r.kind = ReplyKind::NetworkChange;
    return r;
  }
  if (type == 0x40 && p.size() == 3) {
    r.kind = ReplyKind::Ack;
  } else if (type == 0x50 && p.size() == 3) {
    r.kind = ReplyKind::Completion;
  } else if (type == 0x50 && r.socket == 0) {
    r.kind = ReplyKind::Inquiry;
    r.data.assign(p.begin() + 2, p.end() - 1);
  } else if (type == 0x60 && p.size() == 4) {
    r.kind = ReplyKind::Error;
    r.error = p[2];
  } else {
    throw bad(
        "not an acknowledge (z0 4y FF), completion (z0 5y FF), error (z0 6y ee FF) or "
        "inquiry answer (z0 50 .. FF)");
  }
  return r;
}

void ReplyReader::push(const uint8_t* data, size_t n) { buf_.insert(buf_.end(), data, data + n); }

std::optional<Reply> ReplyReader::next() {
  if (buf_.empty()) return std::nullopt;
  const auto ff = std::find(buf_.begin(), buf_.end(), uint8_t{0xFF});
  // Junk before a header, or a packet that runs past 16 bytes: drop it up to the next FF.
  if (!(buf_[0] & 0x80) || (ff == buf_.end() && buf_.size() > kMaxPacket) ||
      (ff != buf_.end() && ff - buf_.begin() + 1 > static_cast<long>(kMaxPacket))) {
    const auto end = ff == buf_.end() ? buf_.end() : ff + 1;
    Bytes junk(buf_.begin(), end);
    buf_.erase(buf_.begin(), end);
    throw ViscaFramingError("VISCA framing error: [" + hex(junk) + "] is not a packet (" +
                                (!(junk[0] & 0x80) ? "no header byte" : "longer than 16 bytes") +
                                "; wrong baud rate or line noise?)",
                            junk);
  }
  if (ff == buf_.end()) return std::nullopt;
  Bytes packet(buf_.begin(), ff + 1);
  buf_.erase(buf_.begin(), ff + 1);
  return parse_reply(packet);
}

PanTiltCounts decode_pan_tilt_position(const Reply& r) {
  if (r.kind != ReplyKind::Inquiry || r.data.size() != 8)
    throw ViscaFramingError("VISCA reply [" + hex(r.raw) +
                                "] is not a Pan-tiltPosInq answer "
                                "(y0 50 0w 0w 0w 0w 0z 0z 0z 0z FF)",
                            r.raw);
  for (uint8_t b : r.data)
    if (b & 0xF0)
      throw ViscaFramingError("VISCA reply [" + hex(r.raw) + "]: position nibbles must be 0p",
                              r.raw);
  return {get_nibbles(r.data, 0), get_nibbles(r.data, 4)};
}

int decode_zoom_position(const Reply& r) {
  if (r.kind != ReplyKind::Inquiry || r.data.size() != 4)
    throw ViscaFramingError("VISCA reply [" + hex(r.raw) +
                                "] is not a ZoomPosInq answer "
                                "(y0 50 0p 0q 0r 0s FF)",
                            r.raw);
  for (uint8_t b : r.data)
    if (b & 0xF0)
      throw ViscaFramingError("VISCA reply [" + hex(r.raw) + "]: zoom nibbles must be 0p", r.raw);
  return get_nibbles(r.data, 0) & 0xFFFF;
}

}  // namespace tether::hw::visca
