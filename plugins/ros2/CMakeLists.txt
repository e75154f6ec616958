# ROS 2 over Eclipse Cyclone DDS (Debian: cyclonedds-dev, cyclonedds-tools), on the wire as
# rmw_cyclonedds puts it (docs/ros2.md). In lib/ the transport (tether_ros2, a shared library
# so that the plugin and the `tether` commands share one participant per domain): raw CDR
# topics, names, QoS, ros_discovery_info and mismatch reports; in nodes/ ros2_publisher and
# ros2_subscriber; in cli/ `tether ros2 list|echo` and `tether bench ros2`.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(WARNING "plugins/ros2: Cyclone DDS not found (apt-get install cyclonedds-dev "
                  "cyclonedds-tools); the ros2 nodes and commands are left out")
  return()
endif()

add_library(tether_ros2 SHARED lib/raw_cdr_type.cpp lib/ros_names.cpp lib/dds_domain.cpp)
target_include_directories(tether_ros2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
# tether::msgs for tether/cdr.hpp (ros_discovery_info is read and written with its XCDR1 codec).
target_link_libraries(tether_ros2 PUBLIC CycloneDDS::ddsc PRIVATE tether::msgs spdlog::spdlog fmt::fmt)
set_target_properties(tether_ros2 PROPERTIES VERSION ${PROJECT_VERSION}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
install(TARGETS tether_ros2 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

tether_add_plugin(tether_ros2_nodes SOURCES nodes/ros2_publisher.cpp nodes/ros2_subscriber.cpp
  nodes/ros2_common.cpp
  LIBRARIES tether_ros2 tether::msgs spdlog::spdlog fmt::fmt)

tether_add_cli_command(tether_ros2_cli SOURCES cli/cmd_ros2.cpp cli/bench_ros2.cpp
  LIBRARIES tether_ros2 tether::msgs spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
