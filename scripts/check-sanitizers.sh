#!/usr/bin/env bash
# Sanitizer builds: AddressSanitizer + UndefinedBehaviorSanitizer running the whole CTest suite,
# and ThreadSanitizer running the tests whose nodes run on several threads (the runtime and
# schedulers, fault injection, recording). Each build has its own folder beside `build`.
# Usage: scripts/check-sanitizers.sh [asan|tsan|all]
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

if [ "$which" = tsan ] || [ "$which" = all ]; then
  echo "== thread: runtime, schedulers and worker pool, faults, recording (build-tsan)"
  configure build-tsan thread
  tsan_tests=(framework_test faults_test node_faults_test sink_faults_test record_graph_test
              record_crash_test)
  cmake --build build-tsan -j "$jobs" --target "${tsan_tests[@]}" fault_child tether_core_nodes \
    tether_record tether_sinks tether_control
  export TETHER_PLUGIN_PATH=$PWD/build-tsan/lib/tether TSAN_OPTIONS="halt_on_error=1 suppressions=$PWD/scripts/tsan.supp"
  for t in "${tsan_tests[@]}"; do
    echo "-- $t"
    build-tsan/tests/"$t" --gtest_brief=1
  done
  echo "thread sanitizer: ${#tsan_tests[@]} test programs clean"
fi
