# Stereo depth (issue 9): calibration, rectification, disparity/depth and truth maps in lib/
# (tether_stereo); the sources (stereo_camera, stereo_video_source, stereo_image_source) and
# the stereo_depth node in nodes/; `tether bench stereo` in cli/.
add_library(tether_stereo STATIC
  lib/stereo_calibration.cpp
  lib/stereo_rectifier.cpp
  lib/stereo_pair_builder.cpp
  lib/stereo_depth.cpp
  lib/disparity_truth.cpp)
target_include_directories(tether_stereo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_stereo PUBLIC tether::msgs opencv_core opencv_imgproc opencv_calib3d
  opencv_imgcodecs)

tether_add_plugin(stereo_depth SOURCES nodes/stereo_depth.cpp LIBRARIES tether_stereo)
tether_add_plugin(stereo_image_source SOURCES nodes/stereo_image_source.cpp
  LIBRARIES tether_stereo)
tether_add_plugin(stereo_video_source SOURCES nodes/stereo_video_source.cpp
  LIBRARIES tether_stereo opencv_videoio)
tether_add_plugin(stereo_camera SOURCES nodes/stereo_camera.cpp
  LIBRARIES tether_stereo opencv_videoio)

tether_add_cli_command(tether_stereo_cli SOURCES cli/cmd_bench_stereo.cpp
  LIBRARIES tether_stereo nlohmann_json::nlohmann_json)
