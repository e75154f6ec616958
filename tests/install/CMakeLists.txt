# The out-of-tree plugin of docs/writing-plugins.md, built against an installed tether.
add_test(NAME install.out_of_tree_plugin
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.out_of_tree_plugin PROPERTIES LABELS "slow;install" TIMEOUT 600)
