// Fuzz target: geometry_msgs/msg/Twist and TwistStamped, nav_msgs/msg/Odometry and Path,
// sensor_msgs/msg/JointState samples (ros2_fuzz.hpp: first byte picks the form).
#include "ros2_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tether_fuzz::Ros2Form forms[] = {
      {"VelocityCommand", "geometry_msgs/msg/Twist"},
      {"VelocityCommand", "geometry_msgs/msg/TwistStamped"},
      {"OdometryPose", "nav_msgs/msg/Odometry"},
      {"Path2D", "nav_msgs/msg/Path"},
      {"PanTiltCommand", "sensor_msgs/msg/JointState"},
  };
  return tether_fuzz::fuzz_ros2_forms(forms, data, size);
}
