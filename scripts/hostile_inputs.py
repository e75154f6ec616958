#!/usr/bin/env python3
"""Hostile inputs through the real `tether` binary, as a tester would try them.

Makes damaged variants of graph files, MCAP logs and track CSVs (seeded, so every run tries the
same inputs), runs the commands that read them under a time and memory limit, and sorts each
outcome: handled (a clear error or a noted partial result), crash (a signal, an exit code tether
never uses), hang (past the time limit), memory (past the limit), silent (exit 0 on a damaged
input without a word about the damage). Also interrupts a recording run with signals.

Usage: scripts/hostile_inputs.py [BUILD_DIR] [--per-kind N] [--seed S] [--keep DIR]
Prints progress on stderr, a table, and a JSON line last.
"""
import argparse
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIME_LIMIT_S = 20
MEMORY_LIMIT = 2 << 30  # bytes of address space per command


def run(cmd, timeout=TIME_LIMIT_S, cwd=None):
    """(outcome, exit code, stderr, peak RSS MiB, seconds) of one command under the limits."""
    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        os.setsid()
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd,
                         preexec_fn=limits)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        return "hang", None, err.decode(errors="replace"), 0, time.monotonic() - t0
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    text = err.decode(errors="replace") + out.decode(errors="replace")
    rc = p.returncode
    if rc < 0:
        outcome = "crash"
    elif "bad_alloc" in text or "std::length_error" in text or "_M_create" in text:
        outcome = "memory"
    elif rc not in (0, 1, 2):
        outcome = "crash"
    else:
        outcome = "ok"
    return outcome, rc, text, ru.ru_maxrss / 1024, time.monotonic() - t0


# --- mutations ----------------------------------------------------------------------------
SNIPPETS = ["{", "[", "]", ": :", "&a x", "*a", "!!binary AAAA", "\t", "\x00", "\xef\xbb\xbf",
            "nodes:", "edges:", "plugin: ", "- a.b -> c.d", "params: {", "'" * 3, "x" * 5000,
            "[" * 600, "1e999999", "-0x7fffffffffffffff", ".nan", "~", "---", "...",
            "include: /dev/zero", "include: /", "${graph_dir}/../../../etc/passwd"]


def mutate_text(rng, text):
    lines = text.split("\n")
    kind = rng.randrange(7)
    if kind == 0 and len(lines) > 1:
        del lines[rng.randrange(len(lines))]
    elif kind == 1:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    elif kind == 2:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif kind == 3:
        s = "\n".join(lines)
        return s[:rng.randrange(len(s) + 1)]
    elif kind == 4:
        i = rng.randrange(len(lines))
        lines.insert(i, rng.choice(SNIPPETS))
    elif kind == 5:
        s = bytearray("\n".join(lines).encode())
        for _ in range(rng.randrange(1, 4)):
            s[rng.randrange(len(s))] = rng.randrange(256)
        return s.decode("latin-1")
    else:
        i = rng.randrange(len(lines))
        line = lines[i]
        if line:
            k = rng.randrange(len(line))
            lines[i] = line[:k] + rng.choice(SNIPPETS) + line[k + 1:]
    return "\n".join(lines)


def mutate_bytes(rng, data):
    """(bytes, kind): a flipped byte, a cut, a lying length, a zeroed or duplicated block."""
    b = bytearray(data)
    kind = rng.choice(["flip", "cut", "length", "zero", "duplicate"])
    if kind == "flip":
        i = rng.randrange(len(b))
        b[i] ^= 1 << rng.randrange(8)
    elif kind == "cut":
        b = b[:rng.randrange(len(b))]
    elif kind == "length":
        i = rng.randrange(max(1, len(b) - 8))
        b[i:i + 8] = rng.choice([b"\xff" * 8, (1 << 40).to_bytes(8, "little"),
                                 (len(b) * 3).to_bytes(8, "little"), b"\x00" * 8])
    elif kind == "zero":
        i = rng.randrange(len(b))
        b[i:i + 64] = bytes(len(b[i:i + 64]))
    else:
        i = rng.randrange(len(b))
        b[i:i] = b[i:i + 128]
    return bytes(b), kind


# --- inputs -------------------------------------------------------------------------------
RECORD_GRAPH = """nodes:
  frames: {plugin: synthetic_person, params: {width: 160, height: 120, frames: 40, fps: 15, realtime: false}}
  det: {plugin: colour_person_detector, params: {init_box: [67, 31, 26, 44]}}
  kf: {plugin: kalman_cv, params: {q: [2000, 2000], r: [9, 9]}}
  rec: {plugin: mcap_recorder, params: {path: '%s', topics: '/measurement,/target,/camera'}}
edges:
  - frames.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - det.target -> rec.in0
  - kf.target -> rec.in1
  - frames.image -> rec.in2
"""

PLAYER_GRAPH = """nodes:
  play: {plugin: mcap_player, params: {path: '%s', rate: 0, target_topic: /target}}
  csv: {plugin: target_csv_writer, params: {path: '%s'}}
edges:
  - play.target -> csv.target
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--per-kind", type=int, default=100, help="inputs per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--keep", help="keep the inputs that were not handled in this folder")
    a = ap.parse_args()
    tether = os.path.join(a.build, "bin", "tether")
    if not os.access(tether, os.X_OK):
        sys.exit(f"{tether} is missing: build first (make build)")
    env_plugins = os.path.join(a.build, "lib", "tether")
    os.environ.setdefault("TETHER_PLUGIN_PATH", env_plugins)
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="tether_hostile_")
    results = {}  # kind -> outcome -> count
    worst = {"rss_mib": 0.0, "seconds": 0.0}
    findings = []

    def note(kind, outcome, rc, text, rss, secs, path, cmd):
        results.setdefault(kind, {}).setdefault(outcome, 0)
        results[kind][outcome] += 1
        worst["rss_mib"] = max(worst["rss_mib"], rss)
        worst["seconds"] = max(worst["seconds"], secs)
        if outcome != "ok":
            findings.append({"kind": kind, "outcome": outcome, "exit": rc, "cmd": " ".join(cmd),
                             "stderr": text.strip().splitlines()[-1:] if text.strip() else []})
            if a.keep and os.path.exists(path):
                os.makedirs(a.keep, exist_ok=True)
                shutil.copy(path, os.path.join(a.keep, f"{kind}_{len(findings)}_{os.path.basename(path)}"))

    # Graph files: mutations of every shipped graph, through check and dot.
    sources = [os.path.join(ROOT, "graphs", f) for f in sorted(os.listdir(os.path.join(ROOT, "graphs")))
               if f.endswith(".yaml")]
    texts = [open(s, encoding="utf-8").read() for s in sources]
    for i in range(a.per_kind):
        text = mutate_text(rng, rng.choice(texts))
        path = os.path.join(work, f"graph_{i}.yaml")
        with open(path, "w", encoding="latin-1") as f:
            f.write(text)
        for sub in ("check", "dot"):
            cmd = [tether, "-q", sub, path]
            outcome, rc, text_out, rss, secs = run(cmd, cwd=ROOT)
            note("graph " + sub, outcome, rc, text_out, rss, secs, path, cmd)
        print(f"\rgraphs {i + 1}/{a.per_kind}", end="", file=sys.stderr)
    print(file=sys.stderr)

    # MCAP logs: a real recording, damaged, through log info, fit kalman and the player.
    log = os.path.join(work, "good.mcap")
    graph = os.path.join(work, "record.yaml")
    with open(graph, "w") as f:
        f.write(RECORD_GRAPH % log)
    outcome, rc, text, _, _ = run([tether, "-q", "run", graph, "--deterministic"], timeout=120, cwd=ROOT)
    if rc != 0:
        sys.exit(f"recording the log to damage failed: {text}")
    data = open(log, "rb").read()
    for i in range(a.per_kind):
        bad, how = mutate_bytes(rng, data)
        path = os.path.join(work, f"log_{i}_{how}.mcap")
        with open(path, "wb") as f:
            f.write(bad)
        player = os.path.join(work, f"play_{i}.yaml")
        with open(player, "w") as f:
            f.write(PLAYER_GRAPH % (path, os.path.join(work, f"play_{i}.csv")))
        damaged = bad != data
        for name, cmd in (("log info", [tether, "log", "info", "--check", path]),
                          ("fit kalman", [tether, "-q", "fit", "kalman", path, "--topic", "/measurement",
                                          "--out", os.path.join(work, f"model_{i}.yaml"), "--plots",
                                          os.path.join(work, f"fit_{i}")]),
                          ("player", [tether, "run", player, "--deterministic"])):
            outcome, rc, text_out, rss, secs = run(cmd, cwd=ROOT)
            low = text_out.lower()
            if (outcome == "ok" and rc == 0 and damaged and
                    not any(w in low for w in ("truncated", "damaged", "corrupt", "crc", "warn"))):
                outcome = "silent"
            note("mcap " + name, outcome, rc, text_out, rss, secs, path, cmd)
        print(f"\rlogs {i + 1}/{a.per_kind}", end="", file=sys.stderr)
    print(file=sys.stderr)

    # Track CSVs: a clean one from the log's measurements, damaged, through fit kalman.
    csv = os.path.join(work, "tracks.csv")
    rows = ["track,t,x,y"]
    for k in range(80):
        rows.append(f"1,{k / 15:.4f},{100 + 2 * k + rng.gauss(0, 2):.3f},{60 + rng.gauss(0, 2):.3f}")
    good_csv = "\n".join(rows) + "\n"
    with open(csv, "w") as f:
        f.write(good_csv)
    csv_snippets = ["nan", "inf", "-inf", "1e999", "", ",,,", "\ufeff", "\r", "track,t,x,y",
                    "9" * 400, "0x10", "1,2", "1,2,3,4,5"]
    for i in range(a.per_kind):
        lines = good_csv.split("\n")
        for _ in range(rng.randrange(1, 4)):
            j = rng.randrange(len(lines))
            cells = lines[j].split(",")
            if rng.random() < 0.5 and cells:
                cells[rng.randrange(len(cells))] = rng.choice(csv_snippets)
                lines[j] = ",".join(cells)
            else:
                lines.insert(j, rng.choice(csv_snippets))
        text = "\n".join(lines)
        if rng.random() < 0.2:
            text = text[:rng.randrange(len(text) + 1)]
        path = os.path.join(work, f"tracks_{i}.csv")
        with open(path, "w") as f:
            f.write(text)
        model = os.path.join(work, f"csv_model_{i}.yaml")
        cmd = [tether, "-q", "fit", "kalman", path, "--out", model, "--plots", os.path.join(work, f"csvfit_{i}")]
        outcome, rc, text_out, rss, secs = run(cmd, cwd=ROOT)
        if outcome == "ok" and rc == 0 and os.path.exists(model):
            body = open(model).read().lower()
            if "nan" in body or "inf" in body:
                outcome = "silent"
        note("csv fit kalman", outcome, rc, text_out, rss, secs, path, cmd)
        print(f"\rcsvs {i + 1}/{a.per_kind}", end="", file=sys.stderr)
    print(file=sys.stderr)

    # Signals: a recording run interrupted at a random moment; the log must close completely.
    trials = max(5, a.per_kind // 10)
    live = os.path.join(work, "live.yaml")
    for i in range(trials):
        path = os.path.join(work, f"live_{i}.mcap")
        with open(live, "w") as f:
            f.write(RECORD_GRAPH.replace("frames: 40", "frames: 100000").replace("realtime: false", "realtime: true") % path)
        sig = rng.choice([signal.SIGINT, signal.SIGTERM])
        p = subprocess.Popen([tether, "-q", "run", live], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, cwd=ROOT)
        # Interrupt a running graph: once its log exists (start-up done), at a random moment.
        deadline = time.monotonic() + TIME_LIMIT_S
        while not os.path.exists(path) and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(rng.uniform(0.2, 2.0))
        p.send_signal(sig)
        try:
            _, err = p.communicate(timeout=TIME_LIMIT_S)
            rc = p.returncode
            info = subprocess.run([tether, "log", "info", "--json", path], capture_output=True, text=True)
            complete = info.returncode == 0 and json.loads(info.stdout.strip().splitlines()[-1]).get("complete")
            outcome = "ok" if rc == 128 + sig and complete else "crash"
            text = err.decode(errors="replace") + f" exit {rc}, log complete: {complete}"
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            outcome, rc, text = "hang", None, ""
        note("signal " + signal.Signals(sig).name, outcome, rc, text, 0, 0, path, ["tether run", live])
        print(f"\rsignals {i + 1}/{trials}", end="", file=sys.stderr)
    print(file=sys.stderr)

    kinds = ["ok", "silent", "crash", "hang", "memory"]
    print(f"{'input kind':<22}" + "".join(f"{k:>8}" for k in ["tried"] + kinds))
    for kind, counts in results.items():
        print(f"{kind:<22}{sum(counts.values()):>8}" + "".join(f"{counts.get(k, 0):>8}" for k in kinds))
    for f in findings[:20]:
        print(f"  {f['outcome']}: {f['cmd']}: {f['stderr']}")
    summary = {"seed": a.seed, "per_kind": a.per_kind, "results": results,
               "peak_rss_mib": round(worst["rss_mib"], 1), "slowest_s": round(worst["seconds"], 2),
               "time_limit_s": TIME_LIMIT_S, "memory_limit_mib": MEMORY_LIMIT >> 20,
               "not_handled": len(findings)}
    shutil.rmtree(work, ignore_errors=True)
    print(json.dumps(summary))
    return 0 if not findings else 1


if __name__ == "__main__":
    sys.exit(main())
