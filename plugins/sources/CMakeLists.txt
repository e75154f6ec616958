tether_add_plugin(tether_synthetic_sources
  SOURCES synthetic_person.cpp
  LIBRARIES opencv_imgproc)
