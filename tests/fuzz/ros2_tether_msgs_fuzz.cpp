// Fuzz target: tether_msgs/msg/FollowerState, StateEstimate, Window, GroundTruth and
// SonarScan samples (ros2_fuzz.hpp: first byte picks the form).
#include "ros2_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tether_fuzz::Ros2Form forms[] = {
      {"FollowerState", "tether_msgs/msg/FollowerState"},
      {"StateEstimate", "tether_msgs/msg/StateEstimate"},
      {"Window", "tether_msgs/msg/Window"},
      {"GroundTruth", "tether_msgs/msg/GroundTruth"},
      {"SonarScan", "tether_msgs/msg/SonarScan"},
  };
  return tether_fuzz::fuzz_ros2_forms(forms, data, size);
}
