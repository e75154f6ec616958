# sim_score: scores a simulated following run (summary JSON line, top-down PNG).
add_library(tether_sim_score_lib STATIC follow_score.cpp top_down_plot.cpp)
target_include_directories(tether_sim_score_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_sim_score_lib PUBLIC ${OpenCV_LIBS} tether_plot)

tether_add_plugin(tether_sim_score SOURCES sim_score.cpp
  LIBRARIES tether::msgs tether_sim_score_lib tether_sim nlohmann_json::nlohmann_json spdlog::spdlog)
target_include_directories(tether_sim_score PRIVATE ${PROJECT_SOURCE_DIR}/plugins/sinks
  ${PROJECT_SOURCE_DIR}/hardware/sim/include ${PROJECT_SOURCE_DIR}/hardware/sim/lib)
