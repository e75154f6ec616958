# Recording and replay: MCAP writer/reader (tether_mcap), message codecs, the mcap_recorder and
# mcap_player nodes, and `tether log info`.
file(GLOB record_schema_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/*/*.json)
set(record_schemas_cpp ${CMAKE_CURRENT_BINARY_DIR}/schemas_embedded.cpp)
add_custom_command(OUTPUT ${record_schemas_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/schemas -DOUT=${record_schemas_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  DEPENDS ${record_schema_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  COMMENT "Embedding JSON schemas for logs")

add_library(tether_mcap STATIC
  mcap_format.cpp mcap_writer.cpp mcap_reader.cpp base64.cpp schemas.cpp ${record_schemas_cpp}
  message_codec.cpp image_codec.cpp packet_codec.cpp)
target_include_directories(tether_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tether_mcap PUBLIC tether::tether nlohmann_json::nlohmann_json
  opencv_core opencv_imgcodecs opencv_imgproc)

# zstd-compressed chunks (written by other tools) are read when libzstd is there (libzstd-dev).
find_path(ZSTD_INCLUDE_DIR zstd.h)
find_library(ZSTD_LIBRARY zstd)
if(ZSTD_INCLUDE_DIR AND ZSTD_LIBRARY)
  target_compile_definitions(tether_mcap PRIVATE TETHER_RECORD_HAVE_ZSTD)
  target_include_directories(tether_mcap PRIVATE ${ZSTD_INCLUDE_DIR})
  target_link_libraries(tether_mcap PRIVATE ${ZSTD_LIBRARY})
endif()

tether_add_plugin(tether_record SOURCES mcap_recorder.cpp mcap_player.cpp
  LIBRARIES tether_mcap spdlog::spdlog fmt::fmt)

tether_add_cli_command(SOURCES cmd_log.cpp LIBRARIES tether_mcap)
