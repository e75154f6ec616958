#include "ros2_common.hpp"

#include <set>
#include <stdexcept>

#if __has_include(<tether/framework_messages.hpp>)
#include <tether/framework_messages.hpp>
#define TETHER_ROS2_HAVE_FRAMEWORK_MESSAGES 1
#endif

namespace tether::ros2 {

void EndpointParams::declare(Spec& s) {
  s.param("topic", &topic, std::string(), "ROS topic name, e.g. /camera/image_raw (DDS topic rt/...)")
      .required();
  s.param("qos", &qos, std::string("default"),
          "default: reliable, volatile, keep-last 10; sensor_data: best effort, keep-last 5; "
          "reliable / best_effort: keep-last `depth`")
      .choices(qos_profile_names());
  s.param("depth", &depth, 0, "keep-last depth (0: the profile's: 10, sensor_data 5)").range(0, 100000);
  s.param("durability", &durability, std::string("volatile"),
          "volatile (ROS default) or transient_local (late joiners get the last `depth` messages)")
      .choices({"volatile", "transient_local"});
  s.param("history", &history, std::string("keep_last"),
          "keep_last (ROS default: the newest `depth` are kept, older unread ones are "
          "overwritten) or keep_all (with reliable: nothing is overwritten; a reader holding "
          "`depth` unread samples makes the writer wait, as a block edge does)")
      .choices({"keep_last", "keep_all"});
  s.param("domain", &domain, -1, "ROS domain id; -1: $ROS_DOMAIN_ID, else 0").range(-1, 232);
  s.param("ros_node", &ros_node, std::string(),
          "ROS node name this endpoint is listed under in `ros2 node list` "
          "(default: tether_<graph file name>)");
  const std::string t = s.config<std::string>("topic", "");
  if (!t.empty()) {
    const std::string err = check_topic_name(t);
    if (!err.empty())
      throw std::invalid_argument("parameter 'topic': '" + t + "' " + err);
  }
}

void ensure_messages_registered() {
#ifdef TETHER_ROS2_HAVE_FRAMEWORK_MESSAGES
  register_framework_messages();
#endif
}

std::string types_with_ros2(bool encode) {
  ensure_messages_registered();
  std::string out;
  const auto& reg = MessageRegistry::global();
  for (const auto& name : reg.ros2_types()) {
    const MessageType* mt = reg.find(name);
    bool ok = false;
    for (const auto& f : mt->ros2) ok |= encode ? static_cast<bool>(f.encode) : static_cast<bool>(f.decode);
    if (ok) out += (out.empty() ? "" : ", ") + name;
  }
  return out.empty() ? "(none registered)" : out;
}

std::string ros_types_known(bool encode) {
  ensure_messages_registered();
  std::set<std::string> types;
  const auto& reg = MessageRegistry::global();
  for (const auto& name : reg.ros2_types())
    for (const auto& f : reg.find(name)->ros2)
      if (encode ? static_cast<bool>(f.encode) : static_cast<bool>(f.decode)) types.insert(f.ros_type);
  std::string out;
  for (const auto& t : types) out += (out.empty() ? "" : ", ") + t;
  return out.empty() ? "(none registered)" : out;
}

}  // namespace tether::ros2
