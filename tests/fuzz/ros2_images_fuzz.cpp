// Fuzz target: sensor_msgs/msg/Image (as Image and as DepthImage), CompressedImage (JPEG and
// PNG through OpenCV) and CameraInfo samples (ros2_fuzz.hpp: first byte picks the form).
#include "ros2_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tether_fuzz::Ros2Form forms[] = {
      {"Image", "sensor_msgs/msg/Image"},
      {"DepthImage", "sensor_msgs/msg/Image"},
      {"Image", "sensor_msgs/msg/CompressedImage"},
      {"CameraInfo", "sensor_msgs/msg/CameraInfo"},
  };
  return tether_fuzz::fuzz_ros2_forms(forms, data, size);
}
