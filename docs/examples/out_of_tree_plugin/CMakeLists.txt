cmake_minimum_required(VERSION 3.18)
project(my_tether_plugins CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(tether REQUIRED)      # -DCMAKE_PREFIX_PATH=<tether install prefix>
# The node and its own message type (brightness_level.*), whose JSON form makes it recordable.
tether_add_plugin(image_brightness SOURCES image_brightness.cpp brightness_level.cpp
  LIBRARIES tether::msgs)
# A `tether hello-brightness` subcommand, in a shared object of its own that `tether` loads
# from TETHER_PLUGIN_PATH before it reads its command line.
tether_add_cli_command(hello_brightness SOURCES hello_brightness.cpp)

# The plugin's test: GoogleTest, with tether/testing.hpp running the node in tether's own runner.
find_package(GTest)
if(GTest_FOUND)
  enable_testing()
  add_executable(image_brightness_test image_brightness_test.cpp)
  target_link_libraries(image_brightness_test PRIVATE tether::msgs GTest::gtest_main)
  add_test(NAME image_brightness_test COMMAND image_brightness_test)
  set_tests_properties(image_brightness_test PROPERTIES
    ENVIRONMENT "TETHER_PLUGIN_PATH=$<TARGET_FILE_DIR:image_brightness>")
endif()
