tether_add_test(framework_test
  SOURCES test_nodes.cpp params_test.cpp packet_test.cpp graph_loader_test.cpp bad_graphs_test.cpp
          runtime_test.cpp
  LIBRARIES spdlog::spdlog)
target_include_directories(framework_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
