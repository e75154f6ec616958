# Fault injection: limits reached, nodes that fail, signals.
tether_add_test(faults_test SOURCES out_of_threads_test.cpp)
add_dependencies(faults_test tether_core_nodes)

# A recording child process (fault_child.cpp) killed, interrupted, hung or out of disk: every
# sink's files stay readable (MCAP, target CSV, command log).
add_executable(fault_child fault_child.cpp)
target_link_libraries(fault_child PRIVATE tether::tether tether::msgs)
target_include_directories(fault_child PRIVATE ${TETHER_TEST_COMMON_DIR})
target_compile_definitions(fault_child PRIVATE TETHER_PLUGIN_DIR="${TETHER_PLUGIN_OUTPUT_DIR}")
set_target_properties(fault_child PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
tether_add_test(sink_faults_test SOURCES sink_faults_test.cpp LIBRARIES tether_mcap)
add_dependencies(sink_faults_test fault_child tether_record tether_sinks tether_control)

# A node that throws in start, process or stop, with a recorder downstream, on both schedulers.
tether_add_test(node_faults_test SOURCES node_faults_test.cpp LIBRARIES tether_mcap)
add_dependencies(node_faults_test tether_record)
