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

# tether_add_cli_command(<name> SOURCES a.cpp [b.cpp] [LIBRARIES libs...])
# Subcommands of the `tether` CLI, written with TETHER_CLI_COMMAND from <tether/cli.hpp>. Out
# of tree, <name> is a plugin shared object (tether_add_plugin, plus CLI11): `tether` loads it
# from TETHER_PLUGIN_PATH like any plugin, before it parses its command line, and lists its
# subcommands. In the tether tree, <name> is an object library that the top-level
# CMakeLists.txt links into the executable.
function(tether_add_cli_command name)
  cmake_parse_arguments(C "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT TARGET CLI11::CLI11)
    find_package(CLI11 REQUIRED)
  endif()
  get_target_property(tether_imported tether::tether IMPORTED)
  if(tether_imported)
    tether_add_plugin(${name} SOURCES ${C_SOURCES} LIBRARIES CLI11::CLI11 ${C_LIBRARIES})
  else()
    add_library(${name} OBJECT ${C_SOURCES})
    target_link_libraries(${name} PRIVATE tether::tether CLI11::CLI11 ${C_LIBRARIES})
  endif()
endfunction()
