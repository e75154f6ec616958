if(TARGET tether_sim_score_lib)
  tether_add_test(follow_score_test SOURCES follow_score_test.cpp LIBRARIES tether_sim_score_lib)
  # graphs/sim scenarios through build/bin/tether: the short ones in every ctest run, the full
  # walks with the issue's goals only under the "scenario" label (make scenarios).
  tether_add_test(scenario_test SOURCES scenario_test.cpp LIBRARIES nlohmann_json::nlohmann_json
    LABELS slow)
  tether_add_test(scenario_full_test SOURCES scenario_test.cpp
    LIBRARIES nlohmann_json::nlohmann_json LABELS scenario)
  target_compile_definitions(scenario_full_test PRIVATE TETHER_SCENARIO_FULL=1)
  tether_add_test(shipped_graphs_test SOURCES shipped_graphs_test.cpp LABELS slow)
  foreach(t scenario_test scenario_full_test shipped_graphs_test)
    add_dependencies(${t} tether_cli tether_sim_world tether_sim_score tether_control
      tether_sinks colour_person_detector tether_kalman_cv)
    foreach(p cnn_tracker stereo_depth tether_visca tether_p2os tether_record otb_source video_source
              tether_synthetic_sources tether_core_nodes)
      if(TARGET ${p})
        add_dependencies(${t} ${p})
      endif()
    endforeach()
  endforeach()
endif()
