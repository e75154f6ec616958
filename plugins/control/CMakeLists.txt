# Control laws (PD eq. 9, PI, limits, gains YAML) in lib/ (tether_control_laws, shared with
# `tether fit gains`), the controller nodes in nodes/ (the tether_control plugin).
add_library(tether_control_laws STATIC lib/control_laws.cpp)
target_include_directories(tether_control_laws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_control_laws PUBLIC yaml-cpp)

tether_add_plugin(tether_control
  SOURCES nodes/pan_tilt_pd.cpp nodes/base_rotation.cpp nodes/face_area_speed.cpp
          nodes/velocity_mux.cpp nodes/command_log.cpp
  LIBRARIES tether::msgs tether_control_laws)
# command_log writes its rows like the CSV sinks (plugins/sinks/row_file.hpp).
target_include_directories(tether_control PRIVATE ${PROJECT_SOURCE_DIR}/plugins/sinks)
