# Fitting from logs: Kalman noise (`tether fit kalman`) and controller gains (`tether fit gains`).
# The libraries in lib/ use the record family's MCAP reader (tether_mcap), the filters family's
# Kalman model (tether_kalman_model), the control family's laws (tether_control_laws) and the
# framework's plots (tether_plot); the commands are in cli/.
find_package(Ceres REQUIRED)

# Position tracks from CSV, ETH/UCY text and MCAP logs.
add_library(tether_fit_data STATIC
  lib/csv_table.cpp lib/track_data.cpp lib/track_csv.cpp lib/eth_trajectories.cpp
  lib/track_log.cpp lib/track_input.cpp lib/log_integrity.cpp)
target_include_directories(tether_fit_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_fit_data PUBLIC Eigen3::Eigen tether_mcap)

# Maximum-likelihood fit of kalman_cv's q and R, its evaluation, and a simulator.
add_library(tether_fit_kalman STATIC
  lib/kalman_fit.cpp lib/kalman_evaluation.cpp lib/chi_square.cpp lib/cv_simulator.cpp
  lib/plugin_defaults.cpp)
target_link_libraries(tether_fit_kalman PUBLIC tether_fit_data tether_kalman_model tether::tether
  Ceres::ceres PRIVATE fmt::fmt)

# Plant identification and gain tuning for the controllers of plugins/control.
add_library(tether_fit_gains STATIC
  lib/response_log.cpp lib/response_mcap.cpp lib/plant_model.cpp lib/plant_simulator.cpp
  lib/plant_identification.cpp lib/closed_loop.cpp lib/gain_tuning.cpp)
target_link_libraries(tether_fit_gains PUBLIC tether_fit_data tether_control_laws Ceres::ceres)

# Reports with plots.
add_library(tether_fit_report STATIC lib/kalman_report.cpp lib/gains_report.cpp)
target_link_libraries(tether_fit_report PUBLIC tether_fit_kalman tether_fit_gains tether_plot
  nlohmann_json::nlohmann_json fmt::fmt)

tether_add_cli_command(tether_fit_cli
  SOURCES cli/cmd_fit.cpp cli/cmd_fit_kalman.cpp cli/cmd_fit_simulate.cpp cli/cmd_fit_gains.cpp
  LIBRARIES tether_fit_report)
