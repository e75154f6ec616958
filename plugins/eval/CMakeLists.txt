# Tracking evaluation: OTB-style scores, OTB's protocols (OPE, TRE, SRE) and OpenCV baseline
# trackers in lib/ (tether_eval), and
# `tether eval` in cli/, which reads OTB sequences (video family: tether_otb) and draws its
# plots with the framework's tether_plot.
add_library(tether_eval STATIC lib/tracking_metrics.cpp lib/protocols.cpp lib/opencv_baseline.cpp)
target_include_directories(tether_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_eval PUBLIC tether::msgs opencv_core opencv_tracking opencv_video)

tether_add_cli_command(tether_eval_cli SOURCES cli/cmd_eval.cpp
  LIBRARIES tether_eval tether_otb tether_plot spdlog::spdlog nlohmann_json::nlohmann_json)
