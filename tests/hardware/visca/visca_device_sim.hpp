// A Sony EVI-D31 on a pseudo-terminal, written from the camera's VISCA command list (EVI-D30/D31
// technical manual), not from tether's driver: it numbers itself on AddressSet, answers
// acknowledge/completion on sockets 1 and 2, syntax errors for packets it does not know or
// parameters out of range, answers the pan/tilt and zoom position inquiries, and moves at the
// speed each command names (pan n * 80/24 deg/s, tilt n * 2.5 deg/s, 8.8 and 12 counts/deg).
// Test switches: silent, garble, disconnect (DeviceSimulator), busy (both sockets held by
// earlier commands, so the next is "buffer full" until they are cancelled).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "tether/hw/device_simulator.hpp"

namespace tether_test {

class ViscaDeviceSim : public tether::hw::DeviceSimulator {
 public:
  ViscaDeviceSim() { start(5); }
  ~ViscaDeviceSim() override { stop(); }

  struct State {
    double pan = 0, tilt = 0;          ///< counts (VISCA sign: pan > 0 right, tilt > 0 up)
    double pan_vel = 0, tilt_vel = 0;  ///< counts/s while driving
    double zoom = 0;
    int address = 0;  ///< 0 until AddressSet
    bool resetting = false;
  };
  State state() const;
  void set_position(double pan_counts, double tilt_counts);
  /// Both sockets held: commands get "buffer full" until a Cancel frees them.
  void set_busy(bool busy);

 protected:
  void on_bytes(const uint8_t* data, size_t n) override;
  void on_tick(double dt_s) override;

 private:
  using Bytes = std::vector<uint8_t>;
  void handle(const Bytes& p);
  void handle_command(const Bytes& p);
  uint8_t reply_header() const { return static_cast<uint8_t>(0x80 | ((s_.address) << 4)); }
  void ack_and_complete_now();
  std::optional<int> take_socket();
  void complete(int socket);
  void syntax_error() { send({reply_header(), 0x60, 0x02, 0xFF}); }

  State s_;
  Bytes pending_;
  // A move towards a goal (absolute, relative, home, reset) holds a socket until it gets there.
  struct Move {
    double pan_goal = 0, tilt_goal = 0, pan_speed = 0, tilt_speed = 0;  // counts, counts/s
    int socket = 0;
    double busy_s = 0;  // Reset: the sweep to the limits and back before it counts as done
  };
  std::optional<Move> move_;
  struct ZoomMove {
    double goal = 0, speed = 0;
    int socket = 0;  // 0: tele/wide drive (no socket held)
  };
  std::optional<ZoomMove> zoom_move_;
  bool socket_busy_[3] = {false, false, false};
  bool busy_knob_ = false;
};

}  // namespace tether_test
