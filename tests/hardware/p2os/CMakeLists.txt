# The P2OS codec against bytes worked out by hand from the Pioneer manual (no I/O), the client
# and the p2os_base node against a simulated Pioneer on a pseudo-terminal, and `tether hw probe
# p2os` through the built binary.
tether_add_test(p2os_codec_test SOURCES p2os_codec_test.cpp LIBRARIES tether_p2os_protocol)
add_library(tether_p2os_device STATIC EXCLUDE_FROM_ALL p2os_device.cpp)
target_link_libraries(tether_p2os_device PUBLIC tether_serial_testing)
target_include_directories(tether_p2os_device PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
tether_add_test(p2os_client_test SOURCES p2os_client_test.cpp
  LIBRARIES tether_p2os_protocol tether_p2os_device)
tether_add_test(p2os_node_test SOURCES p2os_node_test.cpp LIBRARIES tether_p2os_device
  tether_p2os_protocol)
add_dependencies(p2os_node_test tether_p2os)
tether_add_test(p2os_probe_test SOURCES p2os_probe_test.cpp
  LIBRARIES tether_p2os_device nlohmann_json::nlohmann_json)
add_dependencies(p2os_probe_test tether_cli)
tether_add_test(p2os_graph_test SOURCES p2os_graph_test.cpp LIBRARIES tether_p2os_device)
add_dependencies(p2os_graph_test tether_p2os)
