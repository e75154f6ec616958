# The plugin families, one folder each, listed here. A family that is more than nodes keeps its
# static algorithm library in lib/ (that folder is the library's PUBLIC include directory), its
# TETHER_PLUGIN nodes in nodes/ and its `tether` subcommands in cli/; a family of nodes only is
# flat. Families use each other's libraries by target name, which CMake resolves once the
# whole tree is read, so this order is no build order.
add_subdirectory(cnn)       # lib: tether_cnn (libtorch); nodes: cnn_tracker; cli: bench cnn
add_subdirectory(colour)    # lib: tether_colour; nodes: colour_person_detector;
                            # cli: colour-model, bench colour (uses video, filters)
add_subdirectory(control)   # lib: tether_control_laws; nodes: pan_tilt_pd, base_rotation ...
add_subdirectory(core)      # nodes: pass_through, null_sink, tick_source
add_subdirectory(detect)    # lib: tether_person_detect (HOG people detector: init: detect)
add_subdirectory(eval)      # lib: tether_eval; cli: eval (uses video, framework's tether_plot)
add_subdirectory(filters)   # lib: tether_kalman_model; nodes: kalman_cv
add_subdirectory(fit)       # lib: tether_fit_*; cli: fit (uses record, filters, control,
                            # framework's tether_plot)
add_subdirectory(record)    # lib: tether_mcap; nodes: mcap_recorder, mcap_player; cli: log
add_subdirectory(ros2)      # lib: tether_ros2 (Cyclone DDS); nodes: ros2_publisher,
                            # ros2_subscriber; cli: ros2 list|echo, bench ros2
add_subdirectory(sinks)     # nodes: overlay_video_writer, target_csv_writer
add_subdirectory(sources)   # nodes: synthetic_person
add_subdirectory(stereo)    # lib: tether_stereo; nodes: stereo_depth, stereo_camera, stereo_*_source;
                            # cli: bench stereo
add_subdirectory(video)     # lib: tether_otb; nodes: video_source, otb_source
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/live/CMakeLists.txt)
  add_subdirectory(live)    # nodes: none; lib: tether_live (Foxglove WebSocket server); cli: run --live
endif()
