// The framework's own message types (types.hpp, sonar_scan.hpp) in the MessageRegistry: their
// JSON form (json_messages.hpp) and, where ROS 2 has an equivalent, their ROS 2 forms.
#pragma once

#include <tether/message_registry.hpp>

namespace tether {

/// Registers every framework message type's codecs in MessageRegistry::global(); idempotent
/// and thread-safe. Call it before looking framework types up (the recorder, player, live view
/// and ROS 2 nodes do): a linked shared library's static initialisers are not a reliable way.
void register_framework_messages();

/// The JSON forms (json_codecs.cpp).
void register_framework_json(MessageRegistry& registry);
/// The ROS 2 forms (ros2_*.cpp).
void register_framework_ros2(MessageRegistry& registry);

}  // namespace tether
