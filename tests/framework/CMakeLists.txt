tether_add_test(framework_test
  SOURCES test_nodes.cpp params_test.cpp packet_test.cpp graph_loader_test.cpp bad_graphs_test.cpp
          runtime_test.cpp plugin_loader_test.cpp
  LIBRARIES spdlog::spdlog)
target_include_directories(framework_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Built outside the plugin folder: only the ABI test loads it.
add_library(abi_mismatch_plugin MODULE abi_mismatch_plugin.cpp)
target_link_libraries(abi_mismatch_plugin PRIVATE tether::tether)
set_target_properties(abi_mismatch_plugin PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/abi_plugins)
add_dependencies(framework_test abi_mismatch_plugin tether_core_nodes)

# The CLI end to end: exit codes, error output, signals.
add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tether_cli> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES LABELS quick TIMEOUT 120)
