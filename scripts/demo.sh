#!/usr/bin/env bash
# `make demo`: the colour follower closed loop in the simulated corridor (graphs/sim/
# corridor_colour.yaml): no hardware and nothing outside the repository. Prints the run's
# summary and where its video and plot are. DEMO_GRAPH picks another scenario.
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
graph=${DEMO_GRAPH:-graphs/sim/corridor_colour.yaml}
name=$(basename "$graph" .yaml)
mkdir -p output/sim
summary=$("$build/bin/tether" run "$graph" --deterministic | tail -n 1)
python3 - "$summary" "$name" <<'PY'
import json, os, sys
s = json.loads(sys.argv[1])
name = sys.argv[2]
print()
print(f"demo: {s['follower']} follower in the {s['scenario']} scenario: {s['ended']}")
print(f"  followed the person {s['followed_m']:.1f} m; distance error mean {s['distance_error_mean_m']:.2f} m,"
      f" max {s['distance_error_max_m']:.2f} m")
print(f"  {s['frames']} frames at {s['realtime_factor']:.1f}x real time")
for f in [f"output/sim/{name}.avi", f"output/sim/{name}.png", f"output/sim/{name}_distance.png"]:
    if os.path.exists(f):
        print(f"  {f:36s} {os.path.getsize(f):>10d} bytes")
print("the camera view with the track: the .avi; both paths from above and the distance over time: the .png files")
PY
echo "$summary"
