// A message type of this package: the brightness image_brightness measured on a frame.
// TETHER_MESSAGE_TYPE names it; brightness_level.cpp registers its JSON form in tether's
// MessageRegistry, so mcap_recorder logs it and the live view shows it, with no change to
// either.
#pragma once

#include <tether/packet.hpp>

namespace acme {

struct BrightnessLevel {
  double mean_level = 0;  ///< mean grey level of the frame, 0-255
  bool kept = false;      ///< the frame was forwarded (mean_level >= min_level)
};

}  // namespace acme

TETHER_MESSAGE_TYPE(acme::BrightnessLevel, "BrightnessLevel")
