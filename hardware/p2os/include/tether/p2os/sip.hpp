// What a Pioneer sends: the SYNC2 reply that names it, and the standard server information
// packet (SIP, type 0x3S: 0x32 stopped, 0x33 moving) with its odometry, wheel velocities,
// battery and stall flags in platform units, converted with the model's factors
// (DistConvFactor to mm, AngleConvFactor to rad, VelConvFactor to mm/s, DiffConvFactor for the
// turn rate from the wheel velocities).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tether::p2os {

/// Conversion factors of one robot model (its subclass in the SYNC2 reply).
struct RobotModel {
  std::string subclass;   ///< "p2dx", "p3dx-sh", ...
  double angle_conv = 0;  ///< rad per THPOS unit
  double dist_conv = 0;   ///< mm per XPOS/YPOS unit
  double vel_conv = 0;    ///< mm/s per wheel velocity unit
  double diff_conv = 0;   ///< rad/s = (right - left, mm/s) / 2 * diff_conv
};

/// The model of `subclass` (case-insensitive), null when unknown.
const RobotModel* find_model(const std::string& subclass);
/// "p2dx, p2de, ...": the subclasses find_model knows, for error messages.
std::string known_models();

/// The SYNC2 reply: the robot's name, class and subclass (NUL-terminated strings).
struct RobotId {
  std::string name, robot_class, subclass;
};
/// Parses the data of a SYNC2 reply (first byte 2); nullopt when it is not one.
std::optional<RobotId> parse_sync2(const std::vector<uint8_t>& data);

/// True for a standard SIP's type byte (0x32 stopped, 0x33 moving; 0x3S in the manual).
inline bool is_standard_sip(uint8_t type) { return type == 0x32 || type == 0x33; }

/// A standard SIP as sent, in platform units.
struct StandardSip {
  uint8_t type = 0;   ///< 0x32 motors stopped, 0x33 robot moving
  uint16_t xpos = 0;  ///< 15 bits, wraps
  uint16_t ypos = 0;  ///< 15 bits, wraps
  int16_t thpos = 0;  ///< heading
  int16_t lvel = 0, rvel = 0;
  uint8_t battery_dv = 0;  ///< tenths of volts
  bool left_stall = false, right_stall = false;
  uint16_t flags = 0;  ///< bit 0: motors enabled
  bool moving() const { return type == 0x33; }
  bool motors_enabled() const { return flags & 1; }
};
/// Parses a standard SIP's data (from its type byte); nullopt and `why` when it is too short
/// or not a standard SIP.
std::optional<StandardSip> parse_sip(const std::vector<uint8_t>& data, std::string* why = nullptr);

/// Odometry in SI units from successive SIPs: x/y accumulate the 15-bit position's shortest
/// change, so they go on past the roll-over (the first SIP's position is read as a signed
/// 15-bit value: the robot starts near 0 after OPEN).
class Odometry {
 public:
  explicit Odometry(const RobotModel& model) : m_(model) {}
  void update(const StandardSip& s);
  bool valid() const { return have_; }
  double x_m() const { return x_mm_ / 1000; }
  double y_m() const { return y_mm_ / 1000; }
  double theta_rad() const { return theta_; }  ///< (-pi, pi]
  double left_mps() const { return left_; }
  double right_mps() const { return right_; }
  double linear_mps() const { return (left_ + right_) / 2; }
  double angular_radps() const { return angular_; }
  const RobotModel& model() const { return m_; }

 private:
  RobotModel m_;
  bool have_ = false;
  uint16_t raw_x_ = 0, raw_y_ = 0;
  double x_mm_ = 0, y_mm_ = 0, theta_ = 0, left_ = 0, right_ = 0, angular_ = 0;
};

/// The shortest signed change from `from` to `to` of a 15-bit counter.
int wrap15_delta(uint16_t from, uint16_t to);

}  // namespace tether::p2os
