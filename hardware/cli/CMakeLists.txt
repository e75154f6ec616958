# `tether hw probe ...` (tether_hw_cli, linked into `tether` by the top-level CMakeLists.txt).
# hw_probe_command() (include/tether/hw/probe_command.hpp) makes the shared `hw probe` group.
# Each driver folder added after this one (hardware/CMakeLists.txt: serial, cli, visca, p2os)
# adds its own probe source and library to this target, e.g. in hardware/p2os/CMakeLists.txt:
#   target_sources(tether_hw_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli_probe_p2os.cpp)
#   target_link_libraries(tether_hw_cli PRIVATE tether_p2os)
tether_add_cli_command(tether_hw_cli SOURCES probe_command.cpp cli_probe_visca.cpp
  LIBRARIES tether_visca_camera nlohmann_json::nlohmann_json)
target_include_directories(tether_hw_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
