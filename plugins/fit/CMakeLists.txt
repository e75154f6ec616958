# Fitting from logs: Kalman noise (`tether fit kalman`) and controller gains (`tether fit gains`).
find_package(Ceres REQUIRED)

# Position tracks from CSV, ETH/UCY text and MCAP logs.
add_library(tether_fit_data STATIC
  csv_table.cpp track_data.cpp track_csv.cpp eth_trajectories.cpp track_log.cpp track_input.cpp)
target_include_directories(tether_fit_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_fit_data PUBLIC Eigen3::Eigen tether_mcap)

# Maximum-likelihood fit of kalman_cv's q and R, its evaluation, and a simulator.
add_library(tether_fit_kalman STATIC
  kalman_fit.cpp kalman_evaluation.cpp chi_square.cpp cv_simulator.cpp plugin_defaults.cpp)
target_link_libraries(tether_fit_kalman PUBLIC tether_fit_data tether_kalman_model tether::tether
  Ceres::ceres)


# Plant identification and gain tuning for the controllers of plugins/control.
add_library(tether_fit_gains STATIC
  response_log.cpp response_mcap.cpp plant_model.cpp plant_simulator.cpp plant_identification.cpp
  closed_loop.cpp gain_tuning.cpp)
target_link_libraries(tether_fit_gains PUBLIC tether_fit_data tether_control_laws Ceres::ceres)

# Reports with plots.
add_library(tether_fit_report STATIC kalman_report.cpp gains_report.cpp)
target_link_libraries(tether_fit_report PUBLIC tether_fit_kalman tether_fit_gains tether_plot
  nlohmann_json::nlohmann_json fmt::fmt)

tether_add_cli_command(
  SOURCES cmd_fit.cpp cmd_fit_kalman.cpp cmd_fit_simulate.cpp cmd_fit_gains.cpp
  LIBRARIES tether_fit_report)
