# The live view (plugins/live, docs/live.md): its protocol pieces, the runtime hooks it uses,
# and the running server driven by clients nobody here wrote (npm, tests/live/package.json,
# installed by `npm ci` into <build>/live-npm on first use) and by headless Chromium.
if(NOT TARGET tether_live)
  return()
endif()
tether_add_test(live_protocol_unit_test SOURCES foxglove_protocol_test.cpp LIBRARIES tether_live)
tether_add_test(live_runtime_hooks_test SOURCES runtime_hooks_test.cpp)
add_dependencies(live_runtime_hooks_test tether_core_nodes)
tether_add_test(live_protocol_test SOURCES live_protocol_test.cpp LABELS long)
tether_add_test(live_page_test SOURCES live_page_test.cpp LABELS long)
foreach(t live_protocol_test live_page_test)
  add_dependencies(${t} tether_cli foxglove_server tether_synthetic_sources colour_person_detector tether_kalman_cv
    tether_control tether_core_nodes)
endforeach()
# A plugin's own message type gets a channel of the live view (an in-process LiveView).
tether_add_test(live_plugin_type_test SOURCES plugin_type_channels_test.cpp LIBRARIES tether_live)
add_dependencies(live_plugin_type_test tether_core_nodes)
# The shipped Foxglove layout against the colour follower's channels (an in-process LiveView).
tether_add_test(live_layout_test SOURCES layout_test.cpp LIBRARIES tether_live)
add_dependencies(live_layout_test video_source colour_person_detector tether_kalman_cv tether_control)
