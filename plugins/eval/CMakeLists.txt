# Tracking evaluation: OTB-style scores, OpenCV baseline trackers, `tether eval`.
add_library(tether_eval STATIC lib/tracking_metrics.cpp lib/opencv_baseline.cpp)
target_include_directories(tether_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_eval PUBLIC opencv_core opencv_tracking opencv_video)

if(TARGET tether_plot)
  tether_add_cli_command(SOURCES cli/cmd_eval.cpp LIBRARIES tether_eval tether_otb tether_plot)
else()
  message(WARNING "tether_plot not available yet: `tether eval` is not built")
endif()
