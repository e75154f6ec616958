#include "ros_names.hpp"

#include <cctype>
#include <stdexcept>

namespace tether::ros2 {

std::string check_topic_name(const std::string& name) {
  if (name.empty()) return "is empty; give a ROS topic name such as /camera/image_raw";
  const std::string n = name[0] == '/' ? name : "/" + name;
  if (n.size() == 1) return "is only '/'; give a ROS topic name such as /camera/image_raw";
  if (n.back() == '/') return "ends with '/'";
  if (n.find('~') != std::string::npos || n.find('{') != std::string::npos)
    return "uses '~' or '{}' substitutions, which tether graphs do not have; write the name out";
  size_t token_start = 1;
  for (size_t i = 1; i <= n.size(); ++i) {
    if (i == n.size() || n[i] == '/') {
      if (i == token_start) return "has an empty token ('//')";
      if (std::isdigit(static_cast<unsigned char>(n[token_start])))
        return "has a token that starts with a digit ('" + n.substr(token_start, i - token_start) +
               "'); ROS names' tokens start with a letter or '_'";
      token_start = i + 1;
      continue;
    }
    const char c = n[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return std::string("has '") + c +
             "'; ROS topic names use letters, digits, '_' and '/' (e.g. /camera/image_raw)";
  }
  if (n.find("__") != std::string::npos) return "has '__', which ROS 2 names may not contain";
  return "";
}

std::string dds_topic_name(const std::string& ros_topic) {
  return ros_topic.empty() || ros_topic[0] != '/' ? "rt/" + ros_topic : "rt" + ros_topic;
}

std::string ros_topic_name(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) != 0) return "";
  return dds_topic.substr(2);
}

std::string dds_type_name(const std::string& ros_type) {
  const size_t a = ros_type.find('/');
  if (a == std::string::npos || a == 0) return "";
  const size_t b = ros_type.find('/', a + 1);
  if (b == std::string::npos || b == a + 1 || b + 1 >= ros_type.size()) return "";
  if (ros_type.find('/', b + 1) != std::string::npos) return "";
  return ros_type.substr(0, a) + "::" + ros_type.substr(a + 1, b - a - 1) + "::dds_::" +
         ros_type.substr(b + 1) + "_";
}

std::string ros_type_name(const std::string& dds_type) {
  const std::string marker = "::dds_::";
  const size_t m = dds_type.find(marker);
  if (m == std::string::npos || dds_type.size() <= m + marker.size() + 1 || dds_type.back() != '_')
    return dds_type;
  std::string ns = dds_type.substr(0, m);
  std::string out;
  for (size_t i = 0; i < ns.size(); ++i) {
    if (ns.compare(i, 2, "::") == 0) {
      out += '/';
      ++i;
    } else {
      out += ns[i];
    }
  }
  return out + "/" + dds_type.substr(m + marker.size(), dds_type.size() - m - marker.size() - 1);
}

std::string Qos::describe() const {
  const std::string history =
      !keep_all ? "keep-last " + std::to_string(depth)
                : depth > 0 ? "keep-all (at most " + std::to_string(depth) + " held)" : "keep-all";
  return std::string(reliable ? "reliable" : "best effort") + ", " +
         (transient_local ? "transient-local" : "volatile") + ", " + history;
}

const std::vector<std::string>& qos_profile_names() {
  static const std::vector<std::string> names{"default", "sensor_data", "reliable", "best_effort"};
  return names;
}

Qos qos_profile(const std::string& name, int depth, bool transient_local, bool keep_all) {
  Qos q;
  q.transient_local = transient_local;
  q.keep_all = keep_all;
  if (name == "default") {
    q.reliable = true;
    q.depth = 10;
  } else if (name == "sensor_data") {
    q.reliable = false;
    q.depth = 5;
  } else if (name == "reliable") {
    q.reliable = true;
  } else if (name == "best_effort") {
    q.reliable = false;
  } else {
    throw std::invalid_argument("unknown QoS profile '" + name +
                                "'; use default, sensor_data, reliable or best_effort");
  }
  if (depth > 0) q.depth = depth;
  return q;
}

std::string qos_mismatch(const Qos& writer, const Qos& reader) {
  std::string out;
  if (reader.reliable && !writer.reliable)
    out += "reliability: the reader asks for reliable, the writer offers best effort";
  if (reader.transient_local && !writer.transient_local)
    out += std::string(out.empty() ? "" : "; ") +
           "durability: the reader asks for transient-local, the writer offers volatile";
  return out;
}

}  // namespace tether::ros2
