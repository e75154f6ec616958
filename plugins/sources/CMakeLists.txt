tether_add_plugin(tether_synthetic_sources
  SOURCES synthetic_person.cpp
  LIBRARIES tether::msgs opencv_imgproc)
