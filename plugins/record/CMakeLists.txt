# Recording and replay: in lib/ the MCAP writer/reader and message codecs (tether_mcap, shared
# with `tether fit`), in nodes/ the mcap_recorder and mcap_player nodes, in cli/ `tether log`.
# The JSON schemas the logs carry are in schemas/, embedded at build time.
file(GLOB record_schema_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemas/*/*.json)
set(record_schemas_cpp ${CMAKE_CURRENT_BINARY_DIR}/schemas_embedded.cpp)
add_custom_command(OUTPUT ${record_schemas_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/schemas -DOUT=${record_schemas_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  DEPENDS ${record_schema_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  COMMENT "Embedding JSON schemas for logs")

add_library(tether_mcap STATIC
  lib/mcap_format.cpp lib/mcap_writer.cpp lib/mcap_reader.cpp lib/base64.cpp lib/schemas.cpp
  ${record_schemas_cpp} lib/message_codec.cpp lib/image_codec.cpp lib/packet_codec.cpp)
target_include_directories(tether_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_mcap PUBLIC tether::tether tether::msgs nlohmann_json::nlohmann_json
  opencv_core opencv_imgcodecs opencv_imgproc)

# zstd-compressed chunks (written by other tools) are read when libzstd is there (libzstd-dev).
find_path(ZSTD_INCLUDE_DIR zstd.h)
find_library(ZSTD_LIBRARY zstd)
if(ZSTD_INCLUDE_DIR AND ZSTD_LIBRARY)
  target_compile_definitions(tether_mcap PRIVATE TETHER_RECORD_HAVE_ZSTD)
  target_include_directories(tether_mcap PRIVATE ${ZSTD_INCLUDE_DIR})
  target_link_libraries(tether_mcap PRIVATE ${ZSTD_LIBRARY})
endif()
# lz4-compressed chunks (LZ4 frames, as @mcap/core and the mcap CLI write) when liblz4 is there
# (liblz4-dev).
find_path(LZ4_INCLUDE_DIR lz4frame.h)
find_library(LZ4_LIBRARY lz4)
if(LZ4_INCLUDE_DIR AND LZ4_LIBRARY)
  target_compile_definitions(tether_mcap PRIVATE TETHER_RECORD_HAVE_LZ4)
  target_include_directories(tether_mcap PRIVATE ${LZ4_INCLUDE_DIR})
  target_link_libraries(tether_mcap PRIVATE ${LZ4_LIBRARY})
endif()

tether_add_plugin(tether_record SOURCES nodes/mcap_recorder.cpp nodes/mcap_player.cpp
  LIBRARIES tether_mcap spdlog::spdlog fmt::fmt)

tether_add_cli_command(tether_record_cli SOURCES cli/cmd_log.cpp
  LIBRARIES tether_mcap fmt::fmt nlohmann_json::nlohmann_json)
