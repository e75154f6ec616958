# One graph across machines (issue 18, part 5) and the graphs/ros2 graphs, on real Cyclone DDS
# over loopback only: CYCLONEDDS_URI points at tests/ros2/dds/cyclonedds_loopback.xml.
if(NOT TARGET tether_ros2_nodes)
  return()
endif()
set(loopback_dds "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/tests/ros2/dds/cyclonedds_loopback.xml")

# How graphs split: machines, links, the parts, check and dot (no DDS traffic: quick).
tether_add_test(distributed_graph_test SOURCES distributed_graph_test.cpp
  LIBRARIES tether_graph_png)
add_dependencies(distributed_graph_test tether_cli tether_ros2_nodes tether_sim_world tether_sim_score
  tether_control tether_sinks colour_person_detector tether_kalman_cv video_source)

tether_add_test(distributed_cli_test SOURCES distributed_cli_test.cpp LABELS slow)
add_dependencies(distributed_cli_test tether_cli tether_ros2_nodes tether_sim_world
  tether_sim_score tether_control tether_sinks colour_person_detector tether_kalman_cv)

set(scratch ${CMAKE_BINARY_DIR}/test-scratch/distributed)
# graphs/distributed/corridor_colour.yaml as two processes: the first 12 s (slow: ~20 s), and
# the whole walk, 50 m or more at real-time pace (scenario: ~80 s).
add_test(NAME distributed.corridor_two_processes_short
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/corridor_two_processes.sh $<TARGET_FILE:tether_cli>
          ${PROJECT_SOURCE_DIR} ${scratch}/short 12 8 stopped)
add_test(NAME distributed.corridor_two_processes_full
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/corridor_two_processes.sh $<TARGET_FILE:tether_cli>
          ${PROJECT_SOURCE_DIR} ${scratch}/full 0 50 success)
set_tests_properties(distributed.corridor_two_processes_short PROPERTIES LABELS "dds;slow"
  TIMEOUT 120 ENVIRONMENT "${loopback_dds};ROS_DOMAIN_ID=61;TETHER_PLUGIN_PATH=${TETHER_PLUGIN_OUTPUT_DIR}")
set_tests_properties(distributed.corridor_two_processes_full PROPERTIES LABELS "dds;scenario"
  TIMEOUT 300 ENVIRONMENT "${loopback_dds};ROS_DOMAIN_ID=63;TETHER_PLUGIN_PATH=${TETHER_PLUGIN_OUTPUT_DIR}")

# graphs/ros2: camera_to_ros publishes what this test's own participant reads and decodes,
# follow_ros_robot drives /cmd_vel from it (~10 s). The test sets CYCLONEDDS_URI itself (the
# loopback file) for its participant and the processes it starts.
tether_add_test(ros2_graphs_test SOURCES ros2_graphs_test.cpp
  LIBRARIES tether_ros2 opencv_videoio opencv_core LABELS dds)
add_dependencies(ros2_graphs_test tether_cli tether_ros2_nodes video_source
  colour_person_detector tether_kalman_cv tether_control)
