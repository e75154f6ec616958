# Recording and replay: in lib/ the MCAP writer/reader and packet_codec (tether_mcap, shared
# with `tether fit`), in nodes/ the mcap_recorder and mcap_player nodes, in cli/ `tether log`.
# The messages' JSON forms are not here: each type registers its own in the MessageRegistry
# (the framework's in framework/msgs, a plugin's beside its type), and packet_codec looks them up.
add_library(tether_mcap STATIC
  lib/mcap_format.cpp lib/mcap_writer.cpp lib/mcap_reader.cpp lib/packet_codec.cpp
  lib/rosbag2.cpp)
target_include_directories(tether_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(tether_mcap PUBLIC tether::tether tether::msgs nlohmann_json::nlohmann_json)
target_link_libraries(tether_mcap PRIVATE yaml-cpp)  # rosbag2's metadata.yaml

# zstd chunks (the recorder's default) are written and read with libzstd (libzstd-dev).
find_path(ZSTD_INCLUDE_DIR zstd.h)
find_library(ZSTD_LIBRARY zstd)
if(ZSTD_INCLUDE_DIR AND ZSTD_LIBRARY)
  target_compile_definitions(tether_mcap PRIVATE TETHER_RECORD_HAVE_ZSTD)
  target_include_directories(tether_mcap PRIVATE ${ZSTD_INCLUDE_DIR})
  target_link_libraries(tether_mcap PRIVATE ${ZSTD_LIBRARY})
endif()
# lz4 chunks (LZ4 frames, as @mcap/core and the mcap CLI write) with liblz4 (liblz4-dev).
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
