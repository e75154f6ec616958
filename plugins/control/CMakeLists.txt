# Control laws (PD eq. 9, PI, limits, gains YAML) in lib/ (tether_control_laws, shared with
# `tether fit gains`), the controller nodes in nodes/ (the tether_control plugin).
add_library(tether_control_laws STATIC lib/control_laws.cpp)
target_include_directories(tether_control_laws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_control_laws PUBLIC yaml-cpp)

# The stereo follower's navigation (PI following eq. 2-3, odometry, target localisation,
# pure pursuit, the follow supervisor): tether_navigation, on the control laws.
add_library(tether_navigation STATIC lib/pi_follow_law.cpp lib/odometry.cpp
  lib/target_localisation.cpp lib/pure_pursuit.cpp lib/follow_supervisor.cpp)
target_include_directories(tether_navigation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_navigation PUBLIC tether_control_laws tether::msgs)

tether_add_plugin(tether_control
  SOURCES nodes/pan_tilt_pd.cpp nodes/base_rotation.cpp nodes/face_area_speed.cpp
          nodes/velocity_mux.cpp nodes/command_log.cpp nodes/pi_follow.cpp
          nodes/follow_supervisor.cpp nodes/odometry_integrator.cpp
  LIBRARIES tether::msgs tether_control_laws tether_navigation)
# command_log writes its rows like the CSV sinks (plugins/sinks/row_file.hpp).
target_include_directories(tether_control PRIVATE ${PROJECT_SOURCE_DIR}/plugins/sinks)
