# tether_add_plugin(NAME SOURCES a.cpp [b.cpp] [LIBRARIES libs...])
# Builds a loadable plugin module linked against libtether. In the tether tree it lands in
# build/lib/tether/ and is installed beside the others; out of tree it lands in the caller's
# TETHER_PLUGIN_OUTPUT_DIR (default: <build>/plugins), which goes on TETHER_PLUGIN_PATH.
# It links with --no-undefined: a symbol no linked library defines fails the build, not the
# load. Installed, it finds libtether by its RUNPATH: $ORIGIN/.. in the tether tree (plugins
# sit in <prefix>/lib/tether), the installed libtether's folder out of tree.
function(tether_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT P_SOURCES)
    message(FATAL_ERROR "tether_add_plugin(${name}): no SOURCES given")
  endif()
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE tether::tether ${P_LIBRARIES})
  target_link_options(${name} PRIVATE LINKER:--no-undefined)
  if(NOT TETHER_PLUGIN_OUTPUT_DIR)
    set(TETHER_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    LIBRARY_OUTPUT_DIRECTORY ${TETHER_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden)
  get_target_property(tether_imported tether::tether IMPORTED)
  if(tether_imported)
    # Out of tree: the folder the installed libtether is in (set by tetherConfig.cmake).
    if(TETHER_LIBRARY_DIR)
      set_target_properties(${name} PROPERTIES INSTALL_RPATH "${TETHER_LIBRARY_DIR}")
    endif()
  elseif(TETHER_PLUGIN_INSTALL_DIR)
    # In the tree: from <prefix>/<plugin dir> back to <prefix>/<libdir>, where libtether is.
    file(RELATIVE_PATH to_libdir "/prefix/${TETHER_PLUGIN_INSTALL_DIR}"
      "/prefix/${CMAKE_INSTALL_LIBDIR}")
    string(REGEX REPLACE "/$" "" to_libdir "${to_libdir}")
    if(to_libdir)
      set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/${to_libdir}")
    else()
      set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN")
    endif()
  endif()
  if(TETHER_PLUGIN_INSTALL_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION ${TETHER_PLUGIN_INSTALL_DIR})
  endif()
endfunction()

# tether_add_cli_command(SOURCES a.cpp [LIBRARIES libs...]): adds subcommand sources to the
# `tether` executable (in-tree only). Sources use TETHER_CLI_COMMAND from cli_command.hpp.
function(tether_add_cli_command)
  cmake_parse_arguments(C "" "" "SOURCES;LIBRARIES" ${ARGN})
  foreach(s ${C_SOURCES})
    get_filename_component(abs ${s} ABSOLUTE)
    set_property(GLOBAL APPEND PROPERTY TETHER_CLI_SOURCES ${abs})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY TETHER_CLI_LIBRARIES ${C_LIBRARIES})
endfunction()
