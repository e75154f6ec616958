#!/usr/bin/env bash
# tether's pass-through chain beside GStreamer's `fakesrc ! identity x N ! fakesink` (and with
# `queue` elements, so that every hop crosses threads), in the same run, as ratios.
# Usage: bench/chain_vs_gstreamer.sh [BUILD_DIR] [NODES] [MESSAGES] [REPEATS] [WxH]
set -euo pipefail
build=${1:-build}
nodes=${2:-4}
messages=${3:-200000}
repeats=${4:-5}
size=${5:-}
command -v gst-launch-1.0 >/dev/null || { echo "gst-launch-1.0 missing (gstreamer1.0-tools)"; exit 2; }

size_args=()
gst_src="fakesrc num-buffers=%d"
if [ -n "$size" ]; then
  size_args=(--size "$size")
  bytes=$(( ${size%x*} * ${size#*x} * 3 ))
  gst_src="fakesrc num-buffers=%d sizetype=fixed sizemax=$bytes"
fi

pipeline() {  # $1: buffers, $2: 1 for queues between elements
  local p
  p=$(printf "$gst_src" "$1")
  for ((i = 0; i < nodes; i++)); do
    [ "$2" = 1 ] && p="$p ! queue max-size-buffers=64"
    p="$p ! identity"
  done
  [ "$2" = 1 ] && p="$p ! queue max-size-buffers=64"
  echo "$p ! fakesink sync=false"
}

gst_seconds() {  # wall time of a pipeline run, minus the start-up of a one-buffer run
  local t0 t1 t2 t3
  t0=$(date +%s%N); gst-launch-1.0 -q $(pipeline "$messages" "$1") >/dev/null; t1=$(date +%s%N)
  t2=$(date +%s%N); gst-launch-1.0 -q $(pipeline 1 "$1") >/dev/null; t3=$(date +%s%N)
  python3 -c "print(max(1e-9, (($t1 - $t0) - ($t3 - $t2)) / 1e9))"
}

echo "tether bench chain --nodes $nodes --messages $messages ${size_args[*]}" >&2
tether_json=$("$build/bin/tether" -q bench chain --nodes "$nodes" --messages "$messages" \
  --repeats "$repeats" "${size_args[@]}" | tail -n 1)
inline=() threaded=()
for ((r = 0; r < repeats; r++)); do
  echo "gstreamer repeat $((r + 1))/$repeats" >&2
  inline+=("$(gst_seconds 0)")
  threaded+=("$(gst_seconds 1)")
done
python3 - "$tether_json" "$messages" "${inline[*]}" "${threaded[*]}" <<'PY'
import json, statistics, sys
t = json.loads(sys.argv[1]); m = int(sys.argv[2])
gi = m / statistics.median(float(x) for x in sys.argv[3].split())
gt = m / statistics.median(float(x) for x in sys.argv[4].split())
print(f"tether   in-thread {t['inline_msgs_per_s']:12.0f} msg/s   threaded {t['threaded_msgs_per_s']:12.0f} msg/s")
print(f"gstreamer identity {gi:12.0f} msg/s   with queues {gt:12.0f} msg/s")
print(f"tether   worker pool ({t['pool_workers']} workers) {t['pool_msgs_per_s']:12.0f} msg/s")
print(f"hop between threads: p50 {t['threaded_hop_p50_us']:.2f} us, p99 {t['threaded_hop_p99_us']:.2f} us")
print(f"hop in the pool:     p50 {t['pool_hop_p50_us']:.2f} us, p99 {t['pool_hop_p99_us']:.2f} us")
out = dict(t)
out.update({"gst_inline_msgs_per_s": gi, "gst_threaded_msgs_per_s": gt,
            "inline_ratio": t["inline_msgs_per_s"] / gi,
            "threaded_ratio": t["threaded_msgs_per_s"] / gt,
            "pool_ratio": t["pool_msgs_per_s"] / gt})
print(json.dumps(out))
PY
