# The live view (docs/live.md): `tether run GRAPH --live [ADDRESS:]PORT` serves the running
# graph over the Foxglove WebSocket protocol and the built-in page at `/`. In lib/ the
# protocol, the server (websocketpp on standalone Asio, from Debian: libwebsocketpp-dev,
# libasio-dev) and the view of a Runtime (tether_live); in cli/ the `--live` options of
# `tether run` (tether_live_cli, linked into `tether`); in web/ the page, embedded at build
# time and installed.
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(ASIO_INCLUDE_DIR asio.hpp)
if(NOT WEBSOCKETPP_INCLUDE_DIR OR NOT ASIO_INCLUDE_DIR)
  message(WARNING "plugins/live: websocketpp or standalone Asio not found (apt-get install "
                  "libwebsocketpp-dev libasio-dev); tether run --live is left out")
  return()
endif()

file(GLOB live_web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(live_web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets_embedded.cpp)
add_custom_command(OUTPUT ${live_web_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUT=${live_web_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${live_web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the live view's page")

add_library(tether_live STATIC lib/foxglove_protocol.cpp lib/live_server.cpp lib/live_view.cpp
  ${live_web_cpp})
target_include_directories(tether_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_include_directories(tether_live SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(tether_live PRIVATE ASIO_STANDALONE)
target_link_libraries(tether_live PUBLIC tether::tether nlohmann_json::nlohmann_json
  PRIVATE tether_mcap spdlog::spdlog Threads::Threads)

tether_add_cli_command(tether_live_cli SOURCES cli/live_option.cpp
  LIBRARIES tether_live spdlog::spdlog)

install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tether/live/web)
install(DIRECTORY layouts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tether/live/layouts)

# foxglove_server: a node that serves the streams a graph wires to it.
tether_add_plugin(foxglove_server SOURCES nodes/foxglove_server.cpp
  LIBRARIES tether_live tether_mcap spdlog::spdlog)
