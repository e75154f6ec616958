// The ros2msg definitions of the ROS 2 types the framework maps, as rosbag2 stores them.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace tether::ros2 {

/// Own .msg texts of the official types (ros2_definitions_official.cpp, generated) and of the
/// tether_msgs package (embedded from ros2/tether_msgs/msg at build time), keyed "pkg/Type".
const std::map<std::string, std::string>& official_msg_texts();
const std::map<std::string, std::string>& tether_msg_texts();

/// The full text of `ros_type` ("sensor_msgs/msg/Image" or "sensor_msgs/Image") as rosbag2's
/// LocalMessageDefinitionSource writes it: the type's .msg text, then, depth first, for each
/// dependency not yet written (in sorted order of their names) "\n", a line of 80 '=',
/// "MSG: pkg/Type" and its text. Throws std::logic_error for a type whose text is not held.
std::string full_definition(std::string_view ros_type);

}  // namespace tether::ros2
