tether_add_test(stereo_depth_test SOURCES stereo_depth_test.cpp
  LIBRARIES tether_stereo opencv_imgcodecs opencv_imgproc opencv_calib3d)
tether_add_test(stereo_rectify_test SOURCES stereo_rectify_test.cpp
  LIBRARIES tether_stereo opencv_imgproc opencv_calib3d opencv_video opencv_imgcodecs)
tether_add_test(stereo_truth_test SOURCES disparity_truth_test.cpp
  LIBRARIES tether_stereo opencv_imgcodecs)
tether_add_test(stereo_sources_test SOURCES stereo_sources_test.cpp
  LIBRARIES tether_stereo opencv_imgcodecs opencv_videoio opencv_imgproc)
tether_add_test(stereo_bench_test SOURCES stereo_bench_test.cpp
  LIBRARIES tether_stereo opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(stereo_bench_test tether_cli)  # runs the tether binary
