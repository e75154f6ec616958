# plugins/ros2 on real Cyclone DDS, loopback only: CYCLONEDDS_URI points at
# cyclonedds_loopback.xml (multicast off, the peers on localhost) for every case.
if(NOT TARGET tether_ros2)
  return()
endif()
set(ros2_test_plugins ${CMAKE_BINARY_DIR}/tests/ros2_plugins)
add_library(ros2_test_nodes MODULE ros2_test_nodes.cpp)
target_link_libraries(ros2_test_nodes PRIVATE tether::tether tether::msgs)
set_target_properties(ros2_test_nodes PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${ros2_test_plugins})

add_executable(ros2_dds_test ros2_dds_test.cpp)
target_include_directories(ros2_dds_test PRIVATE ${TETHER_TEST_COMMON_DIR})
target_link_libraries(ros2_dds_test PRIVATE tether::tether tether::msgs tether_ros2 GTest::gtest
  GTest::gtest_main)
target_compile_definitions(ros2_dds_test PRIVATE
  TETHER_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TETHER_PLUGIN_DIR="${TETHER_PLUGIN_OUTPUT_DIR}"
  TETHER_ROS2_TEST_PLUGIN_DIR="${ros2_test_plugins}")
set_target_properties(ros2_dds_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# The processes the test starts need the plugins, the test nodes and the CLI.
add_dependencies(ros2_dds_test ros2_test_nodes tether_ros2_nodes tether_cli)
gtest_discover_tests(ros2_dds_test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES LABELS "dds"
  ENVIRONMENT "TETHER_PLUGIN_PATH=${TETHER_PLUGIN_OUTPUT_DIR}:${ros2_test_plugins}"
  ENVIRONMENT_MODIFICATION "CYCLONEDDS_URI=set:file://${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml"
  DISCOVERY_TIMEOUT 60)
