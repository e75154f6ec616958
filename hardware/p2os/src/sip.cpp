#include "tether/p2os/sip.hpp"

#include <strings.h>

#include <cmath>

namespace tether::p2os {

namespace {

// The factors of the Pioneer 2 and 3 DX family (ActivMedia/MobileRobots parameter files).
const RobotModel kModels[] = {
    {"p2dx", 0.001534, 0.840, 1.0, 0.0056},    {"p2de", 0.001534, 0.969, 1.0, 0.0056},
    {"p2d8", 0.001534, 0.485, 1.0, 0.0056},    {"p2d8+", 0.001534, 0.485, 1.0, 0.0056},
    {"p2df", 0.001534, 0.485, 1.0, 0.0060},    {"p3dx", 0.001534, 0.485, 1.0, 0.0056},
    {"p3dx-sh", 0.001534, 1.000, 1.0, 0.0056},
};

uint16_t u16(const std::vector<uint8_t>& d, size_t i) {
  return static_cast<uint16_t>(d[i] | (d[i + 1] << 8));  // little endian, as P2OS sends
}

}  // namespace

const RobotModel* find_model(const std::string& subclass) {
  for (const auto& m : kModels)
    if (strcasecmp(m.subclass.c_str(), subclass.c_str()) == 0) return &m;
  return nullptr;
}

std::string known_models() {
  std::string s;
  for (const auto& m : kModels) s += (s.empty() ? "" : ", ") + m.subclass;
  return s;
}

std::optional<RobotId> parse_sync2(const std::vector<uint8_t>& data) {
  if (data.empty() || data[0] != 2) return std::nullopt;
  std::string f[3];
  size_t i = 1;
  for (auto& s : f) {
    while (i < data.size() && data[i] != 0) s += static_cast<char>(data[i++]);
    if (i >= data.size()) return std::nullopt;  // each string ends with NUL
    ++i;
  }
  return RobotId{f[0], f[1], f[2]};
}

std::optional<StandardSip> parse_sip(const std::vector<uint8_t>& d, std::string* why) {
  // type, XPOS, YPOS, THPOS, L VEL, R VEL, BATTERY, STALL AND BUMPERS, CONTROL, FLAGS,
  // COMPASS, SONAR COUNT; then the sonar readings and the user I/O, which are not read.
  constexpr size_t kMin = 1 + 2 + 2 + 2 + 2 + 2 + 1 + 2 + 2 + 2 + 1 + 1;
  if (d.empty() || !is_standard_sip(d[0])) {
    if (why) *why = "not a standard SIP (type byte not 0x32/0x33)";
    return std::nullopt;
  }
  if (d.size() < kMin) {
    if (why)
      *why = "standard SIP of " + std::to_string(d.size()) + " data bytes, expected at least " +
             std::to_string(kMin);
    return std::nullopt;
  }
  StandardSip s;
  s.type = d[0];
  s.xpos = u16(d, 1) & 0x7FFF;
  s.ypos = u16(d, 3) & 0x7FFF;
  s.thpos = static_cast<int16_t>(u16(d, 5));
  s.lvel = static_cast<int16_t>(u16(d, 7));
  s.rvel = static_cast<int16_t>(u16(d, 9));
  s.battery_dv = d[11];
  s.left_stall = d[12] & 1;   // STALL AND BUMPERS: low byte left motor (+ rear bumpers),
  s.right_stall = d[13] & 1;  // high byte right motor (+ front bumpers)
  s.flags = u16(d, 16);       // after CONTROL (14-15)
  return s;
}

int wrap15_delta(uint16_t from, uint16_t to) {
  int d = (int(to) - int(from)) & 0x7FFF;
  return d >= 0x4000 ? d - 0x8000 : d;
}

void Odometry::update(const StandardSip& s) {
  if (!have_) {
    auto signed15 = [](uint16_t v) { return v >= 0x4000 ? int(v) - 0x8000 : int(v); };
    x_mm_ = signed15(s.xpos) * m_.dist_conv;
    y_mm_ = signed15(s.ypos) * m_.dist_conv;
    have_ = true;
  } else {
    x_mm_ += wrap15_delta(raw_x_, s.xpos) * m_.dist_conv;
    y_mm_ += wrap15_delta(raw_y_, s.ypos) * m_.dist_conv;
  }
  raw_x_ = s.xpos;
  raw_y_ = s.ypos;
  theta_ = std::remainder(s.thpos * m_.angle_conv, 2 * M_PI);
  if (theta_ <= -M_PI) theta_ += 2 * M_PI;
  left_ = s.lvel * m_.vel_conv / 1000;
  right_ = s.rvel * m_.vel_conv / 1000;
  angular_ = (s.rvel - s.lvel) * m_.vel_conv / 2 * m_.diff_conv;
}

}  // namespace tether::p2os
