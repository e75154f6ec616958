// What p2os_base reports besides odometry: battery, motors and the line's health.
#pragma once

#include <cstdint>

#include "tether/packet.hpp"

namespace tether::p2os {

struct BaseStatus {
  double battery_v = 0;         ///< SIP battery, volts
  bool motors_enabled = false;  ///< SIP flags bit 0
  bool moving = false;          ///< SIP type 0x33
  bool left_stall = false, right_stall = false;
  uint64_t checksum_errors = 0;  ///< packets dropped for a wrong checksum so far
  uint64_t framing_errors = 0;   ///< headers dropped for a byte count out of range so far
};

}  // namespace tether::p2os

TETHER_MESSAGE_TYPE(tether::p2os::BaseStatus, "P2osBaseStatus")
