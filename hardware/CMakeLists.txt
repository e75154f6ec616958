# Drivers (robots, cameras) and the simulator that stands in for them, one folder each.
# serial/: termios serial ports shared by the drivers (and a pseudo-terminal pair for their tests);
# cli/: `tether hw probe`; visca/: Sony EVI-D31 head; p2os/: Pioneer base; sim/: simulated world.
foreach(dir serial cli visca p2os sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
