# ROS 2 forms of the framework's messages (tether/cdr.hpp, src/cdr.cpp and ros2_*.cpp): the CDR
# reader and writer, every mapping both ways, bad samples, and the bytes against
# @foxglove/rosmsg2-serialization (npm installs package-lock.json into <build>/ros2-npm).
set(ros2_msgs_src ${PROJECT_SOURCE_DIR}/framework/msgs/src)
tether_add_test(ros2_cdr_test SOURCES cdr_test.cpp)
target_include_directories(ros2_cdr_test PRIVATE ${ros2_msgs_src})
target_link_libraries(ros2_cdr_test PRIVATE fmt::fmt)
tether_add_test(ros2_codecs_test SOURCES ros2_codecs_test.cpp)
target_include_directories(ros2_codecs_test PRIVATE ${ros2_msgs_src})
target_link_libraries(ros2_codecs_test PRIVATE opencv_imgcodecs opencv_imgproc fmt::fmt)
tether_add_test(ros2_vectors_test SOURCES ros2_vectors_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json)

# plugins/ros2 on DDS (helper "dds"): Cyclone on loopback, two tether processes.
add_subdirectory(dds)
