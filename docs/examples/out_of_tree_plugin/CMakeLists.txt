cmake_minimum_required(VERSION 3.18)
project(my_tether_plugins CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(tether REQUIRED)      # -DCMAKE_PREFIX_PATH=<tether install prefix>
tether_add_plugin(image_brightness SOURCES image_brightness.cpp LIBRARIES tether::msgs)
# A `tether hello-brightness` subcommand, in a shared object of its own that `tether` loads
# from TETHER_PLUGIN_PATH before it reads its command line.
tether_add_cli_command(hello_brightness SOURCES hello_brightness.cpp)
