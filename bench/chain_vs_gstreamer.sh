#!/usr/bin/env bash
# tether's pass-through chain beside GStreamer's `fakesrc ! identity x N ! fakesink` (and with
# `queue` elements, so that every hop crosses threads), in the same run, as ratios: in one
# thread, a thread per node, the worker pool, and (IDLE > 0) the pool's chain inside a graph of
# IDLE more pool nodes that never receive anything. Medians over REPEATS, with the range.
# Usage: bench/chain_vs_gstreamer.sh [BUILD_DIR] [NODES] [MESSAGES] [REPEATS] [WxH] [IDLE]
set -euo pipefail
build=${1:-build}
nodes=${2:-4}
messages=${3:-200000}
repeats=${4:-5}
size=${5:-}
idle=${6:-0}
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

echo "tether bench chain --nodes $nodes --messages $messages --repeats $repeats" \
  "--idle-nodes $idle ${size_args[*]}" >&2
tether_json=$("$build/bin/tether" -q bench chain --nodes "$nodes" --messages "$messages" \
  --repeats "$repeats" --idle-nodes "$idle" "${size_args[@]}" | tail -n 1)
inline=() threaded=()
for ((r = 0; r < repeats; r++)); do
  echo "gstreamer repeat $((r + 1))/$repeats" >&2
  inline+=("$(gst_seconds 0)")
  threaded+=("$(gst_seconds 1)")
done
python3 - "$tether_json" "$messages" "${inline[*]}" "${threaded[*]}" <<'PY'
import json, statistics, sys
t = json.loads(sys.argv[1]); m = int(sys.argv[2])
gi_runs = [m / float(x) for x in sys.argv[3].split()]
gt_runs = [m / float(x) for x in sys.argv[4].split()]
gi, gt = statistics.median(gi_runs), statistics.median(gt_runs)
def rng(key):
    return f"[{t[key + '_min']:.0f} .. {t[key + '_max']:.0f}]" if key + "_min" in t else ""
print(f"tether   in-thread {t['inline_msgs_per_s']:12.0f} msg/s {rng('inline_msgs_per_s')}")
print(f"tether   threaded  {t['threaded_msgs_per_s']:12.0f} msg/s {rng('threaded_msgs_per_s')}")
print(f"gstreamer identity {gi:12.0f} msg/s [{min(gi_runs):.0f} .. {max(gi_runs):.0f}]")
print(f"gstreamer queues   {gt:12.0f} msg/s [{min(gt_runs):.0f} .. {max(gt_runs):.0f}]")
print(f"tether   worker pool ({t['pool_workers']} workers) {t['pool_msgs_per_s']:12.0f} msg/s "
      f"{rng('pool_msgs_per_s')}, {t['pool_msgs_per_s'] / t['threaded_msgs_per_s']:.2f}x threaded")
if "pool_idle_msgs_per_s" in t:
    print(f"tether   pool beside {t['idle_nodes']} idle nodes {t['pool_idle_msgs_per_s']:12.0f} msg/s "
          f"{rng('pool_idle_msgs_per_s')}, {t['pool_idle_over_pool']:.2f}x the pool alone")
print("the chain's own rate (the source's first send to the sink's last arrival; the figures "
      "above also count building, starting and ending the graph):")
print(f"  threaded {t['threaded_stream_msgs_per_s']:12.0f} msg/s {rng('threaded_stream_msgs_per_s')}")
print(f"  pool     {t['pool_stream_msgs_per_s']:12.0f} msg/s {rng('pool_stream_msgs_per_s')}, "
      f"{t['pool_stream_over_threaded']:.2f}x threaded")
if "pool_idle_stream_msgs_per_s" in t:
    print(f"  pool beside {t['idle_nodes']} idle nodes {t['pool_idle_stream_msgs_per_s']:12.0f} msg/s "
          f"{rng('pool_idle_stream_msgs_per_s')}, {t['pool_idle_stream_over_pool']:.2f}x the pool alone")
if "pool_over_threaded_paired" in t:
    print(f"per repeat: pool / threaded {t['pool_over_threaded_paired']:.2f} "
          f"[{t['pool_over_threaded_paired_min']:.2f} .. {t['pool_over_threaded_paired_max']:.2f}]")
if "pool_idle_over_pool_paired" in t:
    print(f"per repeat: pool beside idle nodes / pool alone {t['pool_idle_over_pool_paired']:.2f} "
          f"[{t['pool_idle_over_pool_paired_min']:.2f} .. {t['pool_idle_over_pool_paired_max']:.2f}]")
print(f"hop between threads: p50 {t['threaded_hop_p50_us']:.2f} us, p99 {t['threaded_hop_p99_us']:.2f} us")
print(f"hop in the pool:     p50 {t['pool_hop_p50_us']:.2f} us, p99 {t['pool_hop_p99_us']:.2f} us")
out = dict(t)
out.update({"gst_inline_msgs_per_s": gi, "gst_threaded_msgs_per_s": gt,
            "gst_inline_msgs_per_s_min": min(gi_runs), "gst_inline_msgs_per_s_max": max(gi_runs),
            "gst_threaded_msgs_per_s_min": min(gt_runs), "gst_threaded_msgs_per_s_max": max(gt_runs),
            "inline_ratio": t["inline_msgs_per_s"] / gi,
            "threaded_ratio": t["threaded_msgs_per_s"] / gt,
            "pool_ratio": t["pool_msgs_per_s"] / gt})
if "pool_idle_msgs_per_s" in t:
    out["pool_idle_ratio"] = t["pool_idle_msgs_per_s"] / gt
print(json.dumps(out))
PY
