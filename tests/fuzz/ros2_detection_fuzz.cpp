// Fuzz target: vision_msgs/msg/Detection2D samples read as Targets (ros2_fuzz.hpp).
#include "ros2_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tether_fuzz::Ros2Form forms[] = {
      {"Target", "vision_msgs/msg/Detection2D"},
  };
  return tether_fuzz::fuzz_ros2_forms(forms, data, size);
}
