# tether_msgs: the message structs the pipelines share (Image, Target, ...). Header-only; it
# brings in OpenCV's core and Eigen, which the runtime core itself does not need.
add_library(tether_msgs INTERFACE)
add_library(tether::msgs ALIAS tether_msgs)
set_target_properties(tether_msgs PROPERTIES EXPORT_NAME msgs)
target_include_directories(tether_msgs INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tether_msgs INTERFACE tether opencv_core Eigen3::Eigen)
install(TARGETS tether_msgs EXPORT tetherTargets)
install(DIRECTORY include/tether DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
