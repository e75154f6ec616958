# Serial lines for the drivers (tether_serial) and, for their tests, a pseudo-terminal pair and
# a device-simulator thread on its master side (tether_serial_testing, not installed).
add_library(tether_serial STATIC src/serial_port.cpp)
target_include_directories(tether_serial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(tether_serial_testing STATIC EXCLUDE_FROM_ALL testing/src/pty_pair.cpp
  testing/src/device_simulator.cpp)
target_include_directories(tether_serial_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
target_link_libraries(tether_serial_testing PUBLIC tether_serial Threads::Threads)
