// What ros2_publisher and ros2_subscriber share: their DDS parameters, checked at declare
// time so that a bad topic name is a graph error naming the node and the parameter.
#pragma once

#include <tether/message_registry.hpp>
#include <tether/spec.hpp>

#include <string>

#include "dds_domain.hpp"

namespace tether::ros2 {

/// The parameters of a ROS 2 endpoint node, bound to its fields.
struct EndpointParams {
  std::string topic, qos = "default", durability = "volatile", history = "keep_last", ros_node;
  int64_t depth = 0, domain = -1;

  /// Declares topic, qos, depth, durability, history, domain, ros_node; throws std::invalid_argument
  /// (a graph error at the node) for a topic that is not a ROS name.
  void declare(Spec& s);
  Qos qos_value() const {
    return qos_profile(qos, static_cast<int>(depth), durability == "transient_local",
                       history == "keep_all");
  }
  Owner owner(const std::string& tether_node) const {
    return Owner{tether_node, ros_node.empty() ? default_ros_node_name() : sanitize_node_name(ros_node)};
  }
  std::string topic_name() const { return topic[0] == '/' ? topic : "/" + topic; }
};

/// Registers the framework's message types (idempotent) so that the registry is complete.
void ensure_messages_registered();
/// "Image, Target, ..." : the tether types with a ROS 2 form that encodes (decodes).
std::string types_with_ros2(bool encode);
/// "sensor_msgs/msg/Image, ...": the ROS types some tether type reads (writes).
std::string ros_types_known(bool encode);

}  // namespace tether::ros2
