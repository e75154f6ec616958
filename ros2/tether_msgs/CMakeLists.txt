# tether_msgs: the ROS 2 interface package of tether's own message types. Build it in a ROS 2
# workspace (Humble or Jazzy) with colcon, e.g. from the repository root:
#   source /opt/ros/jazzy/setup.bash && colcon build --base-paths ros2
# The same .msg files are embedded in tether (framework/msgs), which writes and reads their CDR
# without ROS installed; docs/ros2.md has the mapping.
cmake_minimum_required(VERSION 3.8)
project(tether_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/FollowerState.msg"
  "msg/GroundTruth.msg"
  "msg/SonarScan.msg"
  "msg/StateEstimate.msg"
  "msg/Window.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
