configure_file(include/tether/version.hpp.in ${CMAKE_BINARY_DIR}/include/tether/version.hpp @ONLY)

add_library(tether SHARED
  core/config_value.cpp
  core/diagnostics.cpp
  core/params.cpp
  core/spec.cpp
  core/plugin_registry.cpp
  core/message_registry.cpp
  core/cli_registry.cpp
  core/graph_loader.cpp
  core/graph_builder.cpp
  core/graph_dot.cpp
  core/graph_machines.cpp
  core/edge_queue.cpp
  core/node_runner.cpp
  core/run_stats.cpp
  core/trace_writer.cpp
  core/deterministic_scheduler.cpp
  core/realtime_scheduler.cpp
  core/runtime.cpp
  core/testing.cpp
)
add_library(tether::tether ALIAS tether)
target_include_directories(tether PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tether
  PUBLIC Threads::Threads
  PRIVATE yaml-cpp spdlog::spdlog fmt::fmt ${CMAKE_DL_LIBS})
set_target_properties(tether PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${TETHER_ABI_VERSION})

add_subdirectory(msgs)
add_subdirectory(tools)

# Install: library, headers, CMake package for out-of-tree plugins.
install(TARGETS tether EXPORT tetherTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/tether DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/include/tether/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tether)
install(EXPORT tetherTargets NAMESPACE tether:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tether)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tetherConfig.cmake.in
  ${CMAKE_BINARY_DIR}/tetherConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tether)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/tetherConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/tetherConfig.cmake ${CMAKE_BINARY_DIR}/tetherConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/TetherPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tether)
