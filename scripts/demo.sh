#!/usr/bin/env bash
# `make demo`: runs the default following graph on generated frames and says what it produced.
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
mkdir -p output/demo
"$build/bin/tether" run graphs/demo.yaml --stats --trace output/demo/trace.json
python3 - <<'PY'
import csv, math, os
rows = list(csv.DictReader(open("output/demo/targets.csv")))
present = [r for r in rows if r.get("present") in ("1", "true", "True")]
print()
print(f"demo: tracked the generated person in {len(present)} of {len(rows)} frames")
for f in ["overlay.avi", "targets.csv", "pan_tilt_commands.csv", "base_commands.csv", "trace.json"]:
    p = os.path.join("output/demo", f)
    if os.path.exists(p):
        print(f"  {p:36s} {os.path.getsize(p):>10d} bytes")
print("open output/demo/overlay.avi to watch it; output/demo/trace.json in Perfetto")
PY
