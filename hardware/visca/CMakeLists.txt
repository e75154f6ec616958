# Sony EVI-D31 over VISCA: the protocol (tether_visca_protocol: packets and replies, no I/O),
# a camera on a serial line (tether_visca_camera, also used by `tether hw probe visca`) and the
# visca_ptz node (the tether_visca plugin).
add_library(tether_visca_protocol STATIC src/visca.cpp)
target_include_directories(tether_visca_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(tether_visca_camera STATIC src/visca_camera.cpp)
target_link_libraries(tether_visca_camera PUBLIC tether_visca_protocol tether_serial)

tether_add_plugin(tether_visca SOURCES nodes/visca_ptz.cpp LIBRARIES tether::msgs tether_visca_camera)
