if(TARGET tether_sim_score_lib)
  tether_add_test(follow_score_test SOURCES follow_score_test.cpp LIBRARIES tether_sim_score_lib)
endif()
