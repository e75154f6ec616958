# cmake -DDIR=ros2/tether_msgs/msg -DOUT=file.cpp -P embed_ros2_msgs.cmake
# Writes a C++ source holding every DIR/<Name>.msg as "tether_msgs/<Name>", byte for byte: the
# texts tether sends as its ros2msg definitions are those of the ROS 2 package.
file(GLOB files ${DIR}/*.msg)
list(SORT files)
set(body "// Generated from ${DIR} by embed_ros2_msgs.cmake; do not edit.\n#include <map>\n#include <string>\n\nnamespace tether::ros2 {\n\nconst std::map<std::string, std::string>& tether_msg_texts() {\n  static const std::map<std::string, std::string> texts = {\n")
foreach(f ${files})
  get_filename_component(stem ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND body "      {\"tether_msgs/${stem}\", R\"tether_msg(${text})tether_msg\"},\n")
endforeach()
string(APPEND body "  };\n  return texts;\n}\n\n}  // namespace tether::ros2\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
