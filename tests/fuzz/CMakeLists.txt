# Fuzz targets, one per parser of outside input: a LLVMFuzzerTestOneInput in <name>_fuzz.cpp,
# its seed corpus in corpus/<name>/ and the inputs of crashes it found in regressions/<name>/.
# With -DTETHER_FUZZ=ON (clang; scripts/fuzz.sh) each is a libFuzzer binary, fuzz_<name>,
# whose CTest test fuzzes for TETHER_FUZZ_SECONDS from the seeds and regressions. In any other
# build each is fuzz_<name>_replay, which runs every seed and regression once (label quick),
# so `make test` catches a regression without clang. docs/fuzzing.md says more.
set(TETHER_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in CTest (TETHER_FUZZ)")
set(TETHER_FUZZ_INPUT_TIMEOUT 10 CACHE STRING "Seconds one input may take before it is a hang")
set(TETHER_FUZZ_RSS_MB 2560 CACHE STRING "Memory (MiB) beyond which an input is an OOM")
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_out ${CMAKE_BINARY_DIR}/fuzz)
if(TETHER_FUZZ)
  add_custom_target(fuzz_targets)
endif()

# tether_add_fuzz_target(NAME SOURCES ... [LIBRARIES ...] [INCLUDES ...])
function(tether_add_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  set(seeds ${fuzz_dir}/corpus/${name})
  set(regressions ${fuzz_dir}/regressions/${name})
  if(TETHER_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${F_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_dependencies(fuzz_targets ${target})
    # New inputs go to the first folder (in the build tree); the repository's are read only.
    file(MAKE_DIRECTORY ${fuzz_out}/corpus/${name} ${fuzz_out}/artifacts/${name})
    add_test(NAME fuzz.${name}
      COMMAND ${target} -max_total_time=${TETHER_FUZZ_SECONDS}
              -timeout=${TETHER_FUZZ_INPUT_TIMEOUT} -rss_limit_mb=${TETHER_FUZZ_RSS_MB}
              -print_final_stats=1 -artifact_prefix=${fuzz_out}/artifacts/${name}/
              ${fuzz_out}/corpus/${name} ${seeds} ${regressions})
    # libFuzzer stops itself; the test timeout only catches a run that cannot stop.
    math(EXPR ctest_timeout "${TETHER_FUZZ_SECONDS} + 300")
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${ctest_timeout}
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} ${F_SOURCES} ${fuzz_dir}/replay_main.cpp)
    add_test(NAME fuzz_replay.${name} COMMAND ${target} ${seeds} ${regressions})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS quick)
  endif()
  target_include_directories(${target} PRIVATE ${fuzz_dir} ${F_INCLUDES})
  target_link_libraries(${target} PRIVATE ${F_LIBRARIES})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endfunction()

# The graph loader and builder, with the core nodes and the framework's test nodes linked in as
# built-in plugins (validation without dlopen; test_nodes.cpp registers a gtest environment).
find_package(GTest REQUIRED)
tether_add_fuzz_target(graph_loader
  SOURCES graph_loader_fuzz.cpp ${PROJECT_SOURCE_DIR}/plugins/core/pass_through.cpp
          ${PROJECT_SOURCE_DIR}/plugins/core/null_sink.cpp
          ${PROJECT_SOURCE_DIR}/plugins/core/tick_source.cpp
          ${PROJECT_SOURCE_DIR}/tests/framework/test_nodes.cpp
  LIBRARIES tether::tether tether::msgs yaml-cpp spdlog::spdlog fmt::fmt GTest::gtest
  INCLUDES ${PROJECT_SOURCE_DIR}/tests/framework)
tether_add_fuzz_target(otb_ground_truth SOURCES otb_ground_truth_fuzz.cpp LIBRARIES tether_otb)
tether_add_fuzz_target(track_csv SOURCES track_csv_fuzz.cpp LIBRARIES tether_fit_data)
tether_add_fuzz_target(eth_trajectories SOURCES eth_trajectories_fuzz.cpp LIBRARIES tether_fit_data)
tether_add_fuzz_target(mcap_reader SOURCES mcap_reader_fuzz.cpp LIBRARIES tether_mcap tether_fit_data)

# The MCAP seeds are written by the project's own writer and codecs: `cmake --build <build>
# --target fuzz_seeds` rewrites corpus/mcap_reader/ (commit the result).
if(ZSTD_LIBRARY AND LZ4_LIBRARY)
  add_executable(make_mcap_seeds EXCLUDE_FROM_ALL make_mcap_seeds.cpp)
  target_include_directories(make_mcap_seeds PRIVATE ${ZSTD_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
  target_link_libraries(make_mcap_seeds PRIVATE tether_mcap ${ZSTD_LIBRARY} ${LZ4_LIBRARY})
  if(TETHER_FUZZ)
    target_link_options(make_mcap_seeds PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
  add_custom_target(fuzz_seeds COMMAND make_mcap_seeds ${fuzz_dir}/corpus/mcap_reader
    DEPENDS make_mcap_seeds COMMENT "Writing the MCAP reader's seed corpus")
endif()
# Serial lines (hardware/): a Pioneer's P2OS packets and SIPs, a VISCA camera's replies.
if(TARGET tether_p2os_protocol)
  tether_add_fuzz_target(p2os_stream SOURCES p2os_stream_fuzz.cpp LIBRARIES tether_p2os_protocol)
endif()
if(TARGET tether_visca_protocol)
  tether_add_fuzz_target(visca_stream SOURCES visca_stream_fuzz.cpp LIBRARIES tether_visca_protocol)
endif()
# The CDR decoders of the framework's ROS 2 forms (framework/msgs/src/ros2_*.cpp), one target
# per family; tests/fuzz/make_ros2_seeds.py writes their seeds from tests/ros2/cdr_vectors.json.
foreach(family images motion detection tether_msgs)
  tether_add_fuzz_target(ros2_${family} SOURCES ros2_${family}_fuzz.cpp LIBRARIES tether::msgs)
endforeach()

# plugins/ros2: the ros_discovery_info decoder (helper "dds").
if(TARGET tether_ros2)
  tether_add_fuzz_target(ros2_discovery_info SOURCES ros2_discovery_info_fuzz.cpp LIBRARIES tether_ros2)
endif()
