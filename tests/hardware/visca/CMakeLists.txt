# VISCA: protocol encoding/parsing, the camera session and the visca_ptz node against a
# simulated EVI-D31 on a pseudo-terminal, and `tether hw probe visca` against it.
tether_add_test(visca_test SOURCES visca_protocol_test.cpp visca_camera_test.cpp
  visca_ptz_test.cpp visca_probe_test.cpp visca_device_sim.cpp
  LIBRARIES tether_visca_camera tether_serial_testing nlohmann_json::nlohmann_json)
add_dependencies(visca_test tether_cli tether_visca)
