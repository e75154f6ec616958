find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers every test may include (scratch folders).
set(TETHER_TEST_COMMON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/common)

# tether_add_test(NAME SOURCES ... [LIBRARIES ...] [LABELS ...])
# A GoogleTest executable whose cases are each registered with CTest. Tests find the shared
# data folder through TETHER_SHARED_DATA and the built plugins through TETHER_PLUGIN_PATH.
function(tether_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${TETHER_TEST_COMMON_DIR})
  target_link_libraries(${name} PRIVATE tether::tether tether::msgs GTest::gtest GTest::gtest_main ${T_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    TETHER_SHARED_DATA="${TETHER_SHARED_DATA}"
    TETHER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TETHER_BINARY_DIR="${PROJECT_BINARY_DIR}"
    TETHER_PLUGIN_DIR="${TETHER_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_LABELS)
    set(T_LABELS quick)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "TETHER_PLUGIN_PATH=${TETHER_PLUGIN_OUTPUT_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# One folder of tests per part of the tree, listed here (common/ holds the shared helpers).
add_subdirectory(framework)
add_subdirectory(video)
add_subdirectory(colour)
add_subdirectory(cnn)
add_subdirectory(detect)
add_subdirectory(filters)
add_subdirectory(control)
add_subdirectory(sinks)
add_subdirectory(record)
add_subdirectory(ros2)
add_subdirectory(distributed)
add_subdirectory(eval)
add_subdirectory(fit)
add_subdirectory(stereo)
add_subdirectory(hardware)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/live/CMakeLists.txt)
  add_subdirectory(live)
endif()
add_subdirectory(fuzz)
add_subdirectory(faults)
add_subdirectory(docs)
add_subdirectory(install)
