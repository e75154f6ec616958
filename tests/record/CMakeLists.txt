# Recording and replay: MCAP files, codecs, recorder/player graphs, crash safety, and the
# reference reader @mcap/core (npm) on our logs.
tether_add_test(record_file_test SOURCES mcap_file_test.cpp LIBRARIES tether_mcap)
if(ZSTD_INCLUDE_DIR AND ZSTD_LIBRARY)  # found by plugins/record: build zstd chunks to read
  target_compile_definitions(record_file_test PRIVATE TETHER_RECORD_HAVE_ZSTD)
  target_include_directories(record_file_test PRIVATE ${ZSTD_INCLUDE_DIR})
  target_link_libraries(record_file_test PRIVATE ${ZSTD_LIBRARY})
endif()
# Chunked, indexed, compressed logs and rosbag2 bags (McapWriter, BagWriter).
tether_add_test(record_chunked_test SOURCES mcap_chunked_test.cpp LIBRARIES tether_mcap yaml-cpp)
# record_test_nodes.cpp makes its frames with OpenCV's imgproc.
tether_add_test(record_codec_test SOURCES codec_test.cpp record_test_nodes.cpp
  LIBRARIES tether_mcap opencv_imgproc)
tether_add_test(record_graph_test SOURCES recorder_player_test.cpp record_test_nodes.cpp
  LIBRARIES tether_mcap opencv_imgproc)
# The graph tests load mcap_recorder/mcap_player and tick_source from the build tree.
add_dependencies(record_graph_test tether_record tether_core_nodes)
# The recorder's inputs follow its topics (in0..inN-1).
tether_add_test(record_inputs_test SOURCES recorder_inputs_test.cpp record_test_nodes.cpp
  LIBRARIES tether_mcap opencv_imgproc)
add_dependencies(record_inputs_test tether_record)

# Crash safety: a child process that records until it is killed or interrupted.
add_executable(record_crash_child crash_child.cpp)
target_link_libraries(record_crash_child PRIVATE tether::tether tether_mcap)
target_include_directories(record_crash_child PRIVATE ${TETHER_TEST_COMMON_DIR})
target_compile_definitions(record_crash_child PRIVATE TETHER_PLUGIN_DIR="${TETHER_PLUGIN_OUTPUT_DIR}")
set_target_properties(record_crash_child PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
tether_add_test(record_crash_test SOURCES crash_safety_test.cpp LIBRARIES tether_mcap)
add_dependencies(record_crash_test record_crash_child tether_record)

# @mcap/core reads our logs (npm installs it into <build>/record-npm on first run).
tether_add_test(record_mcap_core_test SOURCES mcap_core_reader_test.cpp record_test_nodes.cpp
  LIBRARIES tether_mcap opencv_imgproc)
add_dependencies(record_mcap_core_test tether_record)

# rosbag2 bags: profile ros2 decoded by @foxglove/rosmsg2-serialization, npm-written bags played
# (npm installs into <build>/record-npm-ros2).
tether_add_test(record_ros2_bag_test SOURCES ros2_bag_test.cpp record_test_nodes.cpp
  LIBRARIES tether_mcap yaml-cpp)
add_dependencies(record_ros2_bag_test tether_record tether_cli)

# The shipped graphs (graphs/record_track_video.yaml, graphs/replay_kalman.yaml) on vtest.avi.
tether_add_test(record_graphs_test SOURCES record_graphs_test.cpp LIBRARIES tether_mcap)
add_dependencies(record_graphs_test tether_record video_source colour_person_detector
  tether_kalman_cv tether_sinks)

# `tether log info` through the real CLI binary.
tether_add_test(record_log_info_test SOURCES log_info_test.cpp LIBRARIES tether_mcap)
add_dependencies(record_log_info_test tether_cli)

# Lying length fields in hand-crafted logs (McapLimits), each read under a small memory limit;
# lz4/zstd chunks are built when the libraries are there. Also `tether log info` on them.
tether_add_test(record_mcap_limits_test SOURCES mcap_limits_test.cpp LIBRARIES tether_mcap)
add_dependencies(record_mcap_limits_test tether_cli)
foreach(codec ZSTD LZ4)
  if(${codec}_INCLUDE_DIR AND ${codec}_LIBRARY)  # found by plugins/record
    target_compile_definitions(record_mcap_limits_test PRIVATE TETHER_RECORD_HAVE_${codec})
    target_include_directories(record_mcap_limits_test PRIVATE ${${codec}_INCLUDE_DIR})
    target_link_libraries(record_mcap_limits_test PRIVATE ${${codec}_LIBRARY})
  endif()
endforeach()
# @mcap/core writes none/lz4/zstd chunks with npm codecs (<build>/record-npm-compression).
tether_add_test(record_mcap_core_compression_test SOURCES mcap_core_compression_test.cpp
  LIBRARIES tether_mcap)
