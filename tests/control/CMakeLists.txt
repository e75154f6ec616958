tether_add_test(control_laws_test SOURCES control_laws_test.cpp LIBRARIES tether_control_laws)
tether_add_test(control_nodes_test SOURCES control_nodes_test.cpp)
tether_add_test(control_dynamic_test SOURCES control_dynamic_test.cpp)
tether_add_test(navigation_test SOURCES navigation_test.cpp LIBRARIES tether_navigation)
tether_add_test(follow_nodes_test SOURCES follow_nodes_test.cpp LIBRARIES tether_navigation)
add_dependencies(follow_nodes_test tether_control)
# The follower's state and path through mcap_recorder (plugins/record's codecs).
tether_add_test(follow_record_test SOURCES follow_record_test.cpp
  LIBRARIES tether_navigation tether_mcap)
add_dependencies(follow_record_test tether_control tether_record)
