#!/usr/bin/env bash
# Sanitizer builds: AddressSanitizer + UndefinedBehaviorSanitizer running the whole CTest suite,
# and ThreadSanitizer running the tests whose nodes run on several threads (the runtime and
# schedulers, fault injection, recording). Each build has its own folder beside `build`.
# Usage: scripts/check-sanitizers.sh [asan|tsan|all|ci]
#   ci: what .ci/run calls, to stay well inside CI's time: ASan+UBSan over the test programs of
#   the runtime, the fault tests, the MCAP reader/writer/player, the track and OTB readers and
#   the fuzz replays (built alone, not the whole tree), then the TSan part as in `all`.
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
jobs=${JOBS:-$(nproc)}

configure() {  # $1: folder, $2: -fsanitize= list
  local f="-fsanitize=$2 -fno-omit-frame-pointer"
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$f -O1" \
    -DCMAKE_EXE_LINKER_FLAGS="$f" -DCMAKE_SHARED_LINKER_FLAGS="$f" \
    -DCMAKE_MODULE_LINKER_FLAGS="$f" >/dev/null
}

if [ "$which" = asan ] || [ "$which" = all ]; then
  echo "== address,undefined: whole suite (build-asan)"
  configure build-asan address,undefined
  cmake --build build-asan -j "$jobs"
  # Plugins stay loaded until exit (never dlclosed), which LeakSanitizer would call leaks.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 900
fi

if [ "$which" = ci ]; then
  echo "== address,undefined: runtime, faults, recording, readers, fuzz replays (build-asan)"
  configure build-asan address,undefined
  asan_tests=(framework_test plugin_loader_test faults_test node_faults_test sink_faults_test
              record_file_test record_codec_test record_graph_test record_inputs_test
              record_crash_test fit_track_readers_test fit_track_log_test otb_sequence_test
              serial_port_test p2os_codec_test p2os_client_test p2os_node_test
              record_chunked_test ros2_cdr_test ros2_codecs_test)
  # (record_mcap_limits_test also runs the CLI, whose build is most of the tree: not here.)
  fuzz_replays=(graph_loader otb_ground_truth track_csv eth_trajectories mcap_reader p2os_stream
                visca_stream ros2_images ros2_motion ros2_detection ros2_tether_msgs)
  cmake --build build-asan -j "$jobs" --target "${asan_tests[@]}" \
    $(printf 'fuzz_%s_replay ' "${fuzz_replays[@]}") fault_child record_crash_child \
    tether_core_nodes tether_record tether_sinks tether_control tether_p2os
  export TETHER_PLUGIN_PATH=$PWD/build-asan/lib/tether
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  for t in "${asan_tests[@]}"; do
    echo "-- $t"
    build-asan/tests/"$t" --gtest_brief=1
  done
  for f in "${fuzz_replays[@]}"; do
    echo "-- fuzz_${f}_replay"
    build-asan/tests/fuzz_"$f"_replay tests/fuzz/corpus/"$f" tests/fuzz/regressions/"$f"
  done
  unset TETHER_PLUGIN_PATH ASAN_OPTIONS UBSAN_OPTIONS
  echo "address,undefined: ${#asan_tests[@]} test programs and ${#fuzz_replays[@]} fuzz replays clean"
  which=tsan
fi

if [ "$which" = tsan ] || [ "$which" = all ]; then
  echo "== thread: runtime, schedulers and worker pool, faults, recording (build-tsan)"
  configure build-tsan thread
  tsan_tests=(framework_test faults_test node_faults_test sink_faults_test record_graph_test
              record_crash_test)
  # The CNN tracker's training-thread weight swaps, when libtorch is installed (plugins/cnn).
  if [ -e /usr/lib/x86_64-linux-gnu/cmake/Torch/TorchConfig.cmake ]; then
    tsan_tests+=(cnn_weight_swap_test)
  fi
  cmake --build build-tsan -j "$jobs" --target "${tsan_tests[@]}" fault_child tether_core_nodes \
    tether_record tether_sinks tether_control
  export TETHER_PLUGIN_PATH=$PWD/build-tsan/lib/tether TSAN_OPTIONS="halt_on_error=1 suppressions=$PWD/scripts/tsan.supp"
  for t in "${tsan_tests[@]}"; do
    echo "-- $t"
    build-tsan/tests/"$t" --gtest_brief=1
  done
  echo "thread sanitizer: ${#tsan_tests[@]} test programs clean"
fi
