#!/usr/bin/env bash
# graphs/distributed/corridor_colour.yaml as two processes on loopback DDS: the laptop's part in
# the background, the robot's in front, as docs/ros2.md tells users to run them. The robot's
# last stdout line is the scenario's summary JSON; the laptop must end by itself once the
# robot's topics are gone. Checks the summary against the limits given.
#
#   corridor_two_processes.sh TETHER SOURCE_DIR SCRATCH DURATION_S MIN_FOLLOWED_M ENDED
#   (DURATION_S 0: the whole walk; ENDED: the summary's "ended", e.g. success or stopped)
set -u
tether=$1 src=$2 scratch=$3 duration=$4 min_followed=$5 ended=$6
cd "$src" || exit 1
rm -rf "$scratch" && mkdir -p "$scratch"
# CYCLONEDDS_URI (loopback only) comes from the test's environment; a domain of this test's own
# keeps other DDS tests running beside it off its topics.
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-61}
graph=graphs/distributed/corridor_colour.yaml
sets=(--set "score.plot=$scratch/top.png" --set "video.path=$scratch/view.avi")
[ "$duration" != 0 ] && sets+=(--set "sim.duration_s=$duration")
limit=$(( duration == 0 ? 240 : duration + 60 ))

timeout "$limit" "$tether" run "$graph" --machine laptop "${sets[@]}" \
  > "$scratch/laptop.out" 2> "$scratch/laptop.err" &
laptop=$!
sleep 1  # either order works; this is the one the docs show
timeout "$limit" "$tether" run "$graph" --machine robot "${sets[@]}" \
  > "$scratch/robot.out" 2> "$scratch/robot.err"
robot_rc=$?
# The laptop ends when the robot's writers go away: give it a few seconds, not the limit.
for _ in $(seq 1 100); do kill -0 "$laptop" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$laptop" 2>/dev/null; then
  echo "FAIL: the laptop's process did not end within 10 s of the robot's"
  kill -TERM "$laptop"; wait "$laptop"
  tail -5 "$scratch/laptop.err"
  exit 1
fi
wait "$laptop"
laptop_rc=$?
fail=0
[ "$robot_rc" = 0 ] || { echo "FAIL: robot exited $robot_rc"; tail -20 "$scratch/robot.err"; fail=1; }
[ "$laptop_rc" = 0 ] || { echo "FAIL: laptop exited $laptop_rc"; tail -20 "$scratch/laptop.err"; fail=1; }
summary=$(tail -n 1 "$scratch/robot.out")
echo "summary: $summary"
python3 - "$summary" "$min_followed" "$ended" <<'PY' || fail=1
import json, sys
s = json.loads(sys.argv[1])
keys = ["scenario", "follower", "followed_m", "distance_error_mean_m", "distance_error_max_m",
        "replication_error_max_m", "frames", "realtime_factor", "ended"]
bad = []
if list(s)[:len(keys)] != keys: bad.append(f"keys {list(s)[:len(keys)]}")
if s["scenario"] != "corridor" or s["follower"] != "colour": bad.append("scenario/follower")
if s["ended"] != sys.argv[3]: bad.append(f"ended {s['ended']}, expected {sys.argv[3]}")
if s["followed_m"] < float(sys.argv[2]): bad.append(f"followed {s['followed_m']} m < {sys.argv[2]}")
# Real-time pace: the sim waited for no one (a realtime factor under 0.8 is a stalled loop).
if not 0.8 <= s["realtime_factor"] <= 1.2: bad.append(f"realtime_factor {s['realtime_factor']}")
if s["tracked_frames"] < 0.8 * s["frames"]: bad.append(f"tracked {s['tracked_frames']}/{s['frames']}")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
# Both processes really ran their own part.
grep -q "on machine robot" "$scratch/robot.err" || { echo "FAIL: robot did not run its part"; fail=1; }
grep -q "on machine laptop" "$scratch/laptop.err" || { echo "FAIL: laptop did not run its part"; fail=1; }
[ -s "$scratch/view.avi" ] || { echo "FAIL: no video from the robot's writer"; fail=1; }
[ $fail = 0 ] && echo "ok"
exit $fail
