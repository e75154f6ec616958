# Fault injection: limits reached, nodes that fail, signals.
tether_add_test(faults_test SOURCES out_of_threads_test.cpp)
add_dependencies(faults_test tether_core_nodes)
