# Driver tests against device simulators on pseudo-terminals, and the simulator's tests.
foreach(dir serial visca p2os sim score)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
