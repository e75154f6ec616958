# The simulator: tether_sim (world files, rendering, robot and head dynamics; no runtime
# needed) and the tether_sim plugin (node sim_world). docs/sim.md.
add_library(tether_sim STATIC lib/world_file.cpp lib/person_motion.cpp lib/plant.cpp
  lib/robot.cpp lib/skin_palette.cpp lib/textures.cpp lib/renderer.cpp lib/simulation.cpp)
target_include_directories(tether_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib
  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tether_sim PUBLIC tether::msgs opencv_core opencv_imgproc yaml-cpp)
set_target_properties(tether_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The renderer's inner loop: -O3 in every build type (no fast-math: results stay bit-exact).
target_compile_options(tether_sim PRIVATE -O3 -fno-math-errno)

tether_add_plugin(tether_sim_world SOURCES nodes/sim_world.cpp LIBRARIES tether_sim)

# Rendering speed (docs/sim.md): build/bin/bench_sim_render, run from the source root.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_sim_render bench/bench_render.cpp)
  target_link_libraries(bench_sim_render PRIVATE tether_sim opencv_imgcodecs benchmark::benchmark)
  set_target_properties(bench_sim_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/score/CMakeLists.txt)
  add_subdirectory(score)
endif()
