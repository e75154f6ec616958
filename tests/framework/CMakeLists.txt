tether_add_test(framework_test
  SOURCES test_nodes.cpp params_test.cpp packet_test.cpp graph_loader_test.cpp bad_graphs_test.cpp
          runtime_test.cpp lifecycle_test.cpp dynamic_params_test.cpp harness_test.cpp
          histogram_test.cpp graph_scale_test.cpp worker_pool_test.cpp
  LIBRARIES spdlog::spdlog)
target_include_directories(framework_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(framework_test tether_core_nodes)

# The plugin loader, with test plugins built outside the plugin folder (never installed).
tether_add_test(plugin_loader_test SOURCES plugin_loader_test.cpp LIBRARIES spdlog::spdlog)

add_library(abi_mismatch_plugin MODULE abi_mismatch_plugin.cpp)
target_link_libraries(abi_mismatch_plugin PRIVATE tether::tether)
set_target_properties(abi_mismatch_plugin PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/abi_plugins)

# loader_test_plugin(TARGET FOLDER FILE NAME): lib<FILE>.so in tests/loader_plugins/<FOLDER>,
# registering plugin NAME, linked like tether_add_plugin's.
function(loader_test_plugin target folder file name)
  add_library(${target} MODULE named_test_plugin.cpp)
  target_link_libraries(${target} PRIVATE tether::tether)
  target_link_options(${target} PRIVATE LINKER:--no-undefined)
  target_compile_definitions(${target} PRIVATE TETHER_TEST_PLUGIN_NAME="${name}")
  set_target_properties(${target} PROPERTIES PREFIX "lib" OUTPUT_NAME ${file}
    CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/loader_plugins/${folder})
  add_dependencies(plugin_loader_test ${target})
endfunction()
loader_test_plugin(loader_duplicate_first duplicate duplicate_first duplicate_node)
loader_test_plugin(loader_duplicate_second duplicate duplicate_second duplicate_node)
loader_test_plugin(loader_shadowing_pass_through shadow_name shadowing_pass_through pass_through)
loader_test_plugin(loader_core_nodes_stand_in shadow_file tether_core_nodes core_nodes_stand_in)

# Message types: layout_first and layout_second define the struct of "LayoutProbe" with
# other layouts (the second to load is refused); throwing_codecs throws from its
# TETHER_MESSAGE_CODECS function.
function(layout_test_plugin target layout name)
  add_library(${target} MODULE layout_test_plugin.cpp)
  target_link_libraries(${target} PRIVATE tether::tether)
  target_link_options(${target} PRIVATE LINKER:--no-undefined)
  target_compile_definitions(${target} PRIVATE TETHER_TEST_LAYOUT=${layout}
    TETHER_TEST_PLUGIN_NAME="${name}" ${ARGN})
  set_target_properties(${target} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/loader_plugins/layout)
  add_dependencies(plugin_loader_test ${target})
endfunction()
layout_test_plugin(layout_first 1 layout_probe_first)
layout_test_plugin(layout_second 2 layout_probe_second)
layout_test_plugin(throwing_codecs 1 layout_probe_throwing TETHER_TEST_THROWING_CODECS)

# The MessageRegistry itself: lookups, replaced forms, conflicts, failing registrations.
tether_add_test(message_registry_test SOURCES message_registry_test.cpp)

# A plain module, without --no-undefined on purpose: it links, and its load must fail.
add_library(undefined_symbol_plugin MODULE undefined_symbol_plugin.cpp)
target_link_libraries(undefined_symbol_plugin PRIVATE tether::tether)
set_target_properties(undefined_symbol_plugin PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/loader_plugins/undefined)
add_dependencies(plugin_loader_test abi_mismatch_plugin undefined_symbol_plugin tether_core_nodes)

# The CLI end to end: exit codes, error output, signals.
add_test(NAME cli.end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tether_cli> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES LABELS quick TIMEOUT 120)

# `tether dot --png`: the picture of a graph (framework/tools/graph_png.cpp).
tether_add_test(graph_png_test SOURCES graph_png_test.cpp
  LIBRARIES tether_graph_png opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(graph_png_test tether_cli tether_core_nodes video_source colour_person_detector
  tether_kalman_cv tether_control)
