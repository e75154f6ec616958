# Colour face+shirt person detection (paper Sec. II-IV): algorithms in tether_colour, the node
# in the colour_person_detector plugin, and the `tether colour-model` / `tether bench colour`
# commands.
add_library(tether_colour STATIC
  rg_lut.cpp
  binomial_smooth.cpp
  gaussian_colour_model.cpp
  probability_table.cpp
  morphology.cpp
  dilate_until_touch.cpp
  connected_components.cpp
  person_selector.cpp
  model_adaptation.cpp
  model_fitting.cpp
  colour_person_detector.cpp)
target_include_directories(tether_colour PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_colour PUBLIC opencv_core Eigen3::Eigen yaml-cpp)
# The per-pixel loops are written to vectorise; -O3 lets GCC do it in RelWithDebInfo too.
target_compile_options(tether_colour PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)

tether_add_plugin(colour_person_detector SOURCES colour_person_detector_plugin.cpp
  LIBRARIES tether_colour)
