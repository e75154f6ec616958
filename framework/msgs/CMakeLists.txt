# tether_msgs: the message structs the pipelines share (Image, Target, ...) and their codecs,
# registered in the MessageRegistry by tether::register_framework_messages(): JSON (json_*.cpp,
# the schemas in schemas/, embedded at build time) and ROS 2 (ros2_*.cpp). A shared library, so
# that every plugin and the CLI see one copy of the codecs; it brings in OpenCV and Eigen,
# which the runtime core itself does not need.
file(GLOB msgs_schema_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/*/*.json)
set(msgs_schemas_cpp ${CMAKE_CURRENT_BINARY_DIR}/schemas_embedded.cpp)
add_custom_command(OUTPUT ${msgs_schemas_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/schemas -DOUT=${msgs_schemas_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  DEPENDS ${msgs_schema_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  COMMENT "Embedding JSON schemas of the framework messages")

# The .msg texts of the ROS 2 package ros2/tether_msgs, embedded as its types' definitions.
file(GLOB msgs_ros2_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ros2/tether_msgs/msg/*.msg)
set(msgs_ros2_cpp ${CMAKE_CURRENT_BINARY_DIR}/tether_msgs_embedded.cpp)
add_custom_command(OUTPUT ${msgs_ros2_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/ros2/tether_msgs/msg -DOUT=${msgs_ros2_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_ros2_msgs.cmake
  DEPENDS ${msgs_ros2_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_ros2_msgs.cmake
  COMMENT "Embedding the tether_msgs ROS 2 message definitions")

# Every source in src/: the JSON codecs and the ROS 2 ones (added by their own files).
file(GLOB msgs_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tether_msgs SHARED ${msgs_sources} ${msgs_schemas_cpp} ${msgs_ros2_cpp})
add_library(tether::msgs ALIAS tether_msgs)
set_target_properties(tether_msgs PROPERTIES EXPORT_NAME msgs
  VERSION ${PROJECT_VERSION} SOVERSION ${TETHER_ABI_VERSION})
target_include_directories(tether_msgs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(tether_msgs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tether_msgs
  PUBLIC tether opencv_core opencv_imgcodecs Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc)
install(TARGETS tether_msgs EXPORT tetherTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/tether DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
