tether_add_test(fit_chi_square_test SOURCES chi_square_test.cpp LIBRARIES tether_fit_kalman)
tether_add_test(fit_kalman_likelihood_test SOURCES kalman_likelihood_test.cpp
  LIBRARIES tether_fit_kalman)
tether_add_test(fit_kalman_fit_test SOURCES kalman_fit_test.cpp LIBRARIES tether_fit_kalman)
tether_add_test(fit_track_readers_test SOURCES track_readers_test.cpp LIBRARIES tether_fit_kalman)
# Runs build/bin/tether: bad input must give exit code 2 and name the file and line.
tether_add_test(fit_cli_test SOURCES fit_cli_test.cpp LIBRARIES tether_kalman_model
  tether_control_laws nlohmann_json::nlohmann_json)
add_dependencies(fit_cli_test tether_cli tether_kalman_cv tether_control)
tether_add_test(fit_gains_test SOURCES gains_fit_test.cpp LIBRARIES tether_fit_gains tether_fit_kalman)
add_dependencies(fit_gains_test tether_control)
tether_add_test(fit_track_log_test SOURCES track_log_test.cpp LIBRARIES tether_fit_kalman tether_mcap)
# MCAP logs written with the recorder's writer and codecs, fitted through build/bin/tether.
tether_add_test(fit_gains_log_test SOURCES gains_log_test.cpp LIBRARIES tether_fit_gains
  tether_mcap tether_control_laws nlohmann_json::nlohmann_json)
add_dependencies(fit_gains_log_test tether_cli tether_control)
# Degenerate fits, damaged and cut logs, BOM, overflow and partial magic, through build/bin/tether.
tether_add_test(fit_reliability_test SOURCES fit_reliability_test.cpp LIBRARIES tether_fit_kalman
  tether_mcap nlohmann_json::nlohmann_json)
add_dependencies(fit_reliability_test tether_cli tether_kalman_cv tether_control)
