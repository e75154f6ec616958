tether_add_cli_command(
  SOURCES main.cpp cmd_graph.cpp cmd_plugins.cpp cmd_bench_chain.cpp bench_nodes.cpp)

# PNG plots for offline tools (eval, fit, replay).
add_library(tether_plot STATIC plot.cpp)
target_include_directories(tether_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_plot PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
