tether_add_test(tracking_metrics_test SOURCES tracking_metrics_test.cpp LIBRARIES tether_eval)
tether_add_test(eval_protocols_test SOURCES protocols_test.cpp LIBRARIES tether_eval)
tether_add_test(eval_command_test SOURCES eval_command_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc LABELS slow)
tether_add_test(colour_graphs_test SOURCES colour_graphs_test.cpp LIBRARIES opencv_videoio
  LABELS slow)
# The command test runs build/bin/tether.
add_dependencies(eval_command_test tether_cli)
# graphs/stereo_cnn_follow.yaml needs the CNN family, which is skipped without libtorch.
if(TARGET cnn_tracker)
  tether_add_test(stereo_cnn_follow_graph_test SOURCES stereo_cnn_follow_graph_test.cpp
    LIBRARIES opencv_imgcodecs opencv_imgproc LABELS slow)
endif()
