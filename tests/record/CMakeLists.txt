# Recording and replay: MCAP files, codecs, recorder/player graphs, crash safety, and the
# reference reader @mcap/core (npm) on our logs.
tether_add_test(record_file_test SOURCES mcap_file_test.cpp LIBRARIES tether_mcap)
tether_add_test(record_codec_test SOURCES codec_test.cpp record_test_nodes.cpp LIBRARIES tether_mcap)
