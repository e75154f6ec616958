cmake_minimum_required(VERSION 3.18)
project(tether VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Bumped whenever a type a plugin sees changes layout; plugins of another ABI are refused.
set(TETHER_ABI_VERSION 1)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(TETHER_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/tether)
set(TETHER_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/tether)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(TETHER_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui tracking video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

include(cmake/TetherPlugin.cmake)

# Fuzzing (tests/fuzz, scripts/fuzz.sh): with clang, every library is built for libFuzzer's
# coverage and with ASan+UBSan; only the fuzz targets are tests in such a build.
option(TETHER_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(TETHER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TETHER_FUZZ needs clang: CC=clang CXX=clang++ cmake -DTETHER_FUZZ=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(framework)
add_subdirectory(plugins)
if(EXISTS ${CMAKE_SOURCE_DIR}/hardware/CMakeLists.txt)
  add_subdirectory(hardware)
endif()

install(DIRECTORY graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tether/graphs)

include(CTest)
if(BUILD_TESTING AND TETHER_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The `tether` executable: main.cpp and the subcommands (tether_add_cli_command) of the
# framework and of the families, in the order `tether --help` lists them. Plugins that it loads
# at start-up may add more (tether/cli.hpp).
add_executable(tether_cli framework/tools/main.cpp)
set_target_properties(tether_cli PROPERTIES OUTPUT_NAME tether)
target_link_libraries(tether_cli PRIVATE tether::tether tether::msgs CLI11::CLI11 spdlog::spdlog
  tether_tools_cli tether_colour_cli tether_detect_cli tether_eval_cli tether_fit_cli tether_record_cli tether_stereo_cli)
# Commands of families that may be absent (hardware/, plugins/live).
foreach(cli tether_hw_cli tether_sim_cli tether_live_cli tether_ros2_cli)
  if(TARGET ${cli})
    target_link_libraries(tether_cli PRIVATE ${cli})
  endif()
endforeach()
install(TARGETS tether_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
