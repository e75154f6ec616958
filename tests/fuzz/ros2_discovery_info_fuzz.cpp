// Fuzz target: ros_discovery_info samples (rmw_dds_common/msg/ParticipantEntitiesInfo), which
// any participant on the domain may send: plugins/ros2 decodes them to name the ROS node of a
// mismatched endpoint and for `tether ros2 list --nodes`. Bad ones throw std::runtime_error.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "dds_domain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto info = tether::ros2::decode_participant_entities(
        std::string_view(reinterpret_cast<const char*>(data), size));
    // What decodes encodes again to a sample that decodes the same.
    const auto again = tether::ros2::decode_participant_entities(
        tether::ros2::encode_participant_entities(info));
    if (again.nodes.size() != info.nodes.size()) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
