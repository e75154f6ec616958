// Sony VISCA as the EVI-D30/D31 speaks it (Sony, "EVI-D30/D31 Technical Manual", command list):
// packets the controller sends and the replies it gets, with no I/O (visca_camera.hpp talks
// to a serial line with them). A packet is a header (1sss brrr: sender, broadcast bit,
// receiver), up to 14 bytes, and the terminator FF; the controller is address 0 and cameras
// 1..7, so camera 1's commands start 81 and its replies 90 (z = address + 8).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::hw::visca {

using Bytes = std::vector<uint8_t>;

/// EVI-D31 ranges. Pan FC90h..0370h is -100..+100 deg (+: right), tilt FED4h..012Ch is
/// -25..+25 deg (+: up), so one count is 1/8.8 deg pan and 1/12 deg tilt (the manual: "88
/// relative steps turn the camera 10 degrees"). Speed n is n * 80/24 deg/s pan (01h..18h) and
/// n * 2.5 deg/s tilt (01h..14h). Zoom 0000h (wide) .. 03FFh (tele).
constexpr double kPanCountsPerDeg = 8.8;
constexpr double kTiltCountsPerDeg = 12.0;
constexpr int kPanMinCounts = -880, kPanMaxCounts = 880;
constexpr int kTiltMinCounts = -300, kTiltMaxCounts = 300;
constexpr int kPanSpeedMax = 0x18, kTiltSpeedMax = 0x14;
constexpr double kPanDegPerSpeed = 80.0 / 24, kTiltDegPerSpeed = 2.5;
constexpr int kZoomMax = 0x3FF;
constexpr size_t kMaxPacket = 16;

enum class PanDir : uint8_t { Left = 0x01, Right = 0x02, Stop = 0x03 };
enum class TiltDir : uint8_t { Up = 0x01, Down = 0x02, Stop = 0x03 };

/// Thrown by the encoders for values outside the device's ranges.
struct ViscaRangeError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Commands. `address` is the camera's, 1..7.
Bytes address_set();                            ///< 88 30 01 FF: number the daisy chain from 1
Bytes if_clear_broadcast();                     ///< 88 01 00 01 FF: clear every camera's buffers
Bytes if_clear(int address);                    ///< 8x 01 00 01 FF
Bytes command_cancel(int address, int socket);  ///< 8x 2p FF
Bytes pan_tilt_drive(int address, PanDir pan, TiltDir tilt, int pan_speed, int tilt_speed);
Bytes pan_tilt_stop(int address);  ///< drive stop (speeds 01, directions 03)
Bytes pan_tilt_absolute(int address, int pan_speed, int tilt_speed, int pan_counts,
                        int tilt_counts);
Bytes pan_tilt_relative(int address, int pan_speed, int tilt_speed, int pan_counts,
                        int tilt_counts);
Bytes pan_tilt_home(int address);   ///< 8x 01 06 04 FF
Bytes pan_tilt_reset(int address);  ///< 8x 01 06 05 FF: re-initialise the mechanism
Bytes zoom_stop(int address);
Bytes zoom_tele(int address, std::optional<int> speed = {});  ///< standard, or variable 2..7
Bytes zoom_wide(int address, std::optional<int> speed = {});
Bytes zoom_direct(int address, int position);  ///< 0..03FFh
Bytes pan_tilt_position_inquiry(int address);  ///< 8x 09 06 12 FF
Bytes zoom_position_inquiry(int address);      ///< 8x 09 04 47 FF

// Units.
int pan_counts_from_deg(double deg);   ///< rounded, clamped to the pan range
int tilt_counts_from_deg(double deg);  ///< rounded, clamped to the tilt range
inline double pan_deg_from_counts(int c) { return c / kPanCountsPerDeg; }
inline double tilt_deg_from_counts(int c) { return c / kTiltCountsPerDeg; }
/// Speed step for |deg_per_s|, at most max_step; 0 below half a step (the axis stops).
int pan_speed_for(double deg_per_s, int max_step = kPanSpeedMax);
int tilt_speed_for(double deg_per_s, int max_step = kTiltSpeedMax);

// Replies.
enum class ReplyKind {
  Ack,            ///< z0 4y FF: accepted into socket y
  Completion,     ///< z0 5y FF: the command of socket y is done
  Error,          ///< z0 6y ee FF
  Inquiry,        ///< z0 50 data.. FF: answer to an inquiry
  AddressSet,     ///< 88 30 0n FF: the chain's next free address (cameras + 1)
  IfClear,        ///< 88 01 00 01 FF came back round the chain
  NetworkChange,  ///< z0 38 FF: a camera was plugged in or out
};

struct Reply {
  ReplyKind kind = ReplyKind::Ack;
  int address = 0;       ///< the camera that sent it (0 for broadcasts)
  int socket = 0;        ///< Ack, Completion, Error
  uint8_t error = 0;     ///< Error: 01 length, 02 syntax, 03 buffer full, 04 cancelled, ...
  int next_address = 0;  ///< AddressSet
  Bytes data;            ///< Inquiry: the bytes between 50 and FF
  Bytes raw;             ///< the whole packet
};

/// "syntax error", "command buffer full", ...; "error 0xNN" for codes the manual lacks.
std::string error_name(uint8_t code);
/// "90 50 01 02 FF".
std::string hex(const Bytes& b);

/// A reply that breaks the framing rules, with the offending bytes.
struct ViscaFramingError : std::runtime_error {
  Bytes bytes;
  ViscaFramingError(const std::string& what, Bytes b)
      : std::runtime_error(what), bytes(std::move(b)) {}
};

/// Parses one complete packet (header .. FF). Throws ViscaFramingError when it is not a reply
/// a camera sends (bad header, too long, a byte with bit 7 set inside, an unknown message).
Reply parse_reply(const Bytes& packet);

/// Splits a byte stream into packets at FF. Bytes before a header (bit 7 set) or a packet
/// longer than 16 bytes are framing errors; the bytes up to the next FF are dropped with it.
class ReplyReader {
 public:
  void push(const uint8_t* data, size_t n);
  /// The next reply, nullopt when no whole packet is buffered; throws ViscaFramingError (the
  /// bad bytes are consumed, the next call goes on after them).
  std::optional<Reply> next();
  size_t buffered() const { return buf_.size(); }
  void clear() { buf_.clear(); }

 private:
  Bytes buf_;
};

/// Inquiry decoders (throw ViscaFramingError on a reply of the wrong shape).
struct PanTiltCounts {
  int pan = 0, tilt = 0;
};
PanTiltCounts decode_pan_tilt_position(const Reply& r);
int decode_zoom_position(const Reply& r);

}  // namespace tether::hw::visca
