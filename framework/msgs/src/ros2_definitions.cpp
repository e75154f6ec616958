#include "ros2_definitions.hpp"

#include <functional>
#include <regex>
#include <set>
#include <stdexcept>

namespace tether::ros2 {

namespace {

const std::string* own_text(const std::string& type) {
  for (const auto* texts : {&official_msg_texts(), &tether_msg_texts()}) {
    auto it = texts->find(type);
    if (it != texts->end()) return &it->second;
  }
  return nullptr;
}

// "pkg/msg/Type" or "pkg/Type" -> "pkg/Type".
std::string short_name(std::string_view ros_type) {
  std::string t(ros_type);
  const auto msg = t.find("/msg/");
  if (msg != std::string::npos) t.erase(msg, 4);
  return t;
}

// The field types a .msg text names, as rosbag2 finds them: the first word of each line that
// is not a primitive, qualified with the text's own package when it has none.
std::set<std::string> dependencies(const std::string& text, const std::string& package) {
  static const std::regex field_type(R"((?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+)");
  static const std::set<std::string> primitives = {
      "bool",  "byte",   "char",  "float32", "float64", "int8",   "uint8",
      "int16", "uint16", "int32", "uint32",  "int64",   "uint64", "string"};
  std::set<std::string> deps;
  for (std::sregex_iterator it(text.begin(), text.end(), field_type), end; it != end; ++it) {
    std::string type = (*it)[1];
    if (primitives.count(type)) continue;
    deps.insert(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return deps;
}

}  // namespace

std::string full_definition(std::string_view ros_type) {
  const std::string root = short_name(ros_type);
  std::set<std::string> seen;
  std::function<std::string(const std::string&, int)> append = [&](const std::string& type,
                                                                    int depth) {
    if (depth <= 0) throw std::logic_error("ROS 2 definition of " + root + " nests too deep");
    const std::string* text = own_text(type);
    if (!text)
      throw std::logic_error("no .msg text of " + type + " (needed by " + root +
                             "): add it to framework/msgs/update_ros2_definitions.js");
    std::string result = *text;
    for (const std::string& dep : dependencies(*text, type.substr(0, type.find('/')))) {
      if (!seen.insert(dep).second) continue;
      result += "\n" + std::string(80, '=') + "\nMSG: " + dep + "\n";
      result += append(dep, depth - 1);
    }
    return result;
  };
  return append(root, 50);
}

}  // namespace tether::ros2
