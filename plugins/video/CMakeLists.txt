# Frame sources: the OTB sequence loader in lib/ (tether_otb, shared with `tether eval` and
# `tether bench colour`), and in nodes/ cameras and video files (video_source) and OTB image
# sequences (otb_source).
add_library(tether_otb STATIC lib/otb_sequence.cpp)
target_include_directories(tether_otb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_otb PUBLIC tether::msgs opencv_core opencv_imgcodecs)

tether_add_plugin(video_source SOURCES nodes/video_source.cpp
  LIBRARIES tether::msgs opencv_videoio opencv_imgproc)
tether_add_plugin(otb_source SOURCES nodes/otb_source.cpp LIBRARIES tether_otb)
