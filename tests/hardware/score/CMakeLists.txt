if(TARGET tether_sim_score_lib)
  tether_add_test(follow_score_test SOURCES follow_score_test.cpp LIBRARIES tether_sim_score_lib)
  # graphs/sim scenarios through build/bin/tether; the full walks only in `make scenarios`.
  tether_add_test(scenario_test SOURCES scenario_test.cpp LIBRARIES nlohmann_json::nlohmann_json
    LABELS slow)
  add_dependencies(scenario_test tether_cli tether_sim_world tether_sim_score)
endif()
