#!/usr/bin/env bash
# Fuzzing with libFuzzer (clang): configures build-fuzz (-DTETHER_FUZZ=ON: every library
# instrumented, ASan+UBSan), builds the fuzz targets of tests/fuzz and runs each from its seed
# corpus and regressions. New inputs collect in build-fuzz/fuzz/corpus/<target>; a crash, hang
# or OOM is written to build-fuzz/fuzz/artifacts/<target>/ and makes the script fail.
# Usage: scripts/fuzz.sh [long|ci|build] [TARGET...]
#   long (default, `make fuzz`): FUZZ_SECONDS (300) per target
#   ci: 30 s per target (FUZZ_SECONDS overrides), for CI
#   build: configure and build only
# The targets: graph_loader otb_ground_truth track_csv eth_trajectories mcap_reader p2os_stream
# visca_stream ros2_images ros2_motion ros2_detection ros2_tether_msgs.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-long}
[ $# -gt 0 ] && shift
dir=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(graph_loader otb_ground_truth track_csv eth_trajectories mcap_reader p2os_stream visca_stream
  ros2_images ros2_motion ros2_detection ros2_tether_msgs)
case $mode in
  long) seconds=${FUZZ_SECONDS:-300} ;;
  ci) seconds=${FUZZ_SECONDS:-30} ;;
  build) seconds=0 ;;
  *) echo "usage: scripts/fuzz.sh [long|ci|build] [TARGET...]" >&2; exit 2 ;;
esac

if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a \
    >/dev/null 2>&1; then
  echo "fuzzing needs clang and libFuzzer: sudo apt-get install clang libclang-rt-14-dev" >&2
  exit 2
fi
if [ ! -f "$dir/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTETHER_FUZZ=ON >/dev/null
fi
cmake --build "$dir" -j "$jobs" --target $(printf 'fuzz_%s ' "${targets[@]}")
[ "$seconds" -gt 0 ] || exit 0

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$dir/fuzz/corpus/$t" "$dir/fuzz/artifacts/$t"
  echo "== $t: ${seconds} s"
  if ! "$dir/tests/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
      -print_final_stats=1 -artifact_prefix="$dir/fuzz/artifacts/$t/" "$dir/fuzz/corpus/$t" \
      "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" >"$dir/fuzz/$t.log" 2>&1; then
    failed+=("$t")
    echo "   FOUND a crash, hang or OOM: $dir/fuzz/$t.log, input in $dir/fuzz/artifacts/$t/"
    # CI keeps only this output: show the report and the input itself.
    grep -m1 -A24 -E '^==[0-9]+==|^ALARM|^SUMMARY|out-of-memory' "$dir/fuzz/$t.log" | sed 's/^/   | /' || true
    for a in "$dir/fuzz/artifacts/$t"/*; do
      [ -f "$a" ] && { echo "   input $a (base64):"; base64 -w 96 "$a" | head -40 | sed 's/^/   | /'; }
    done
  fi
  grep -E '^stat::(number_of_executed_units|new_units_added|peak_rss_mb)' "$dir/fuzz/$t.log" |
    sed 's/^stat::/   /' || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]} (docs/fuzzing.md: turn each into a regression)"
  exit 1
fi
echo "fuzzing: ${#targets[@]} targets, ${seconds} s each, nothing found"
