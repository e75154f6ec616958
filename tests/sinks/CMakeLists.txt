tether_add_test(sinks_test SOURCES sinks_test.cpp LIBRARIES opencv_videoio)
