# Recording sinks: overlay video of the tracked target, CSV of targets.
tether_add_plugin(tether_sinks SOURCES overlay_video_writer.cpp target_csv_writer.cpp
  LIBRARIES tether::msgs opencv_imgproc opencv_videoio)
