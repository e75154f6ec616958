# Constant-velocity Kalman filter: the model in lib/ (tether_kalman_model, shared with
# `tether fit kalman` and `tether bench colour`), the kalman_cv node in nodes/.
add_library(tether_kalman_model STATIC lib/kalman_cv_model.cpp)
target_include_directories(tether_kalman_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_kalman_model PUBLIC Eigen3::Eigen yaml-cpp)

tether_add_plugin(tether_kalman_cv SOURCES nodes/kalman_cv.cpp
  LIBRARIES tether::msgs tether_kalman_model)
