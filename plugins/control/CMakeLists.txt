# Control laws (PD eq. 9, PI, limits, gains YAML): shared with `tether fit gains`.
add_library(tether_control_laws STATIC control_laws.cpp)
target_include_directories(tether_control_laws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_control_laws PUBLIC yaml-cpp)

tether_add_plugin(tether_control
  SOURCES pan_tilt_pd.cpp base_rotation.cpp face_area_speed.cpp velocity_mux.cpp command_log.cpp
  LIBRARIES tether_control_laws)
