# The documented example plugins (docs/examples) and their tests, built in the tree too, so
# that docs/writing-plugins.md shows code that compiles and passes.
set(examples ${PROJECT_SOURCE_DIR}/docs/examples)
tether_add_test(docs_example_test
  SOURCES ${examples}/out_of_tree_plugin/image_brightness.cpp
          ${examples}/out_of_tree_plugin/brightness_level.cpp
          ${examples}/out_of_tree_plugin/image_brightness_test.cpp
          ${examples}/centre_nodes.cpp ${examples}/centre_nodes_test.cpp
  LIBRARIES opencv_core)
add_dependencies(docs_example_test tether_core_nodes)
