// ROS 2 names as rmw_cyclonedds puts them on DDS: topic "/a/b" is DDS topic "rt/a/b", type
// "pkg/msg/Name" is DDS type "pkg::msg::dds_::Name_"; and the QoS profiles the nodes offer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tether::ros2 {

/// "" when `name` is a valid absolute ROS 2 topic name, else what is wrong with it. A name
/// without the leading '/' is taken as absolute (tether has no node namespaces).
std::string check_topic_name(const std::string& name);
/// "/camera/image_raw" (or "camera/image_raw") -> "rt/camera/image_raw".
std::string dds_topic_name(const std::string& ros_topic);
/// "rt/camera/image_raw" -> "/camera/image_raw"; "" when the DDS topic is not a ROS topic.
std::string ros_topic_name(const std::string& dds_topic);
/// "sensor_msgs/msg/Image" -> "sensor_msgs::msg::dds_::Image_"; "" when not pkg/msg/Name.
std::string dds_type_name(const std::string& ros_type);
/// "sensor_msgs::msg::dds_::Image_" -> "sensor_msgs/msg/Image"; the input when not of that form.
std::string ros_type_name(const std::string& dds_type);

/// What a ROS 2 endpoint offers or asks for.
struct Qos {
  bool reliable = true;
  bool transient_local = false;
  /// KEEP_ALL history: nothing unread is overwritten. With `reliable` a reader whose history
  /// holds `depth` unread samples takes no more, so the writer waits (a "block" edge).
  bool keep_all = false;
  int depth = 10;  ///< keep-last depth; with keep_all the most samples held (0: no limit)
  /// "reliable, volatile, keep-last 10", "reliable, volatile, keep-all (at most 4 held)".
  std::string describe() const;
};

/// The profiles of the `qos` parameter: default (reliable, volatile, keep-last 10),
/// sensor_data (best effort, volatile, keep-last 5), reliable and best_effort (keep-last
/// `depth`); `depth` <= 0 keeps the profile's depth. `keep_all`: KEEP_ALL history instead,
/// at most `depth` samples held (resource limits). Throws std::invalid_argument for another
/// name.
Qos qos_profile(const std::string& name, int depth, bool transient_local = false,
                bool keep_all = false);
const std::vector<std::string>& qos_profile_names();

/// "" when a writer offering `writer` and a reader asking for `reader` match, else the
/// policies that differ ("reliability: the reader asks for reliable, the writer offers best
/// effort").
std::string qos_mismatch(const Qos& writer, const Qos& reader);

}  // namespace tether::ros2
