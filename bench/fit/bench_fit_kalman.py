#!/usr/bin/python3
"""Speed of `tether fit kalman` beside statsmodels' state-space MLE on the same data.

Both fit the same model to the same simulated CSV: constant velocity, white acceleration q per
axis, R diagonal, exact diffuse initial state, variable time steps and missed detections.
statsmodels runs a custom MLEModel with time-varying transition and process noise (its
UnobservedComponents cannot take variable steps). statsmodels' time: reading the CSV, model
setup and fit() (after the Python imports). tether's: reading plus fit (from the command's
"timing:" line), the command's in-process "seconds" (adds plugin loading and the evaluation of
the default and fitted filters), and the wall clock of the whole process (adds process start,
dynamic linking of the CLI, plots), beside the wall clock of a whole statsmodels process
(interpreter start, imports, read, fit). All three ratios are printed; the goal is the first.

  bench/fit/bench_fit_kalman.py [--tether build/bin/tether] [--samples 10000] [--runs 5]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import statsmodels.api as sm


class ConstantVelocity(sm.tsa.statespace.MLEModel):
    """State [x, vx, y, vy]; x_{t+1} = A(dt_t) x_t + w_t, w_t ~ N(0, Q(dt_t)); z_t = C x_t + v_t."""

    def __init__(self, z, t, start):
        super().__init__(z, k_states=4, k_posdef=4, initialization="diffuse")
        n = len(t)
        dt = np.diff(t, append=t[-1] + np.median(np.diff(t)))
        self["design"] = np.array([[1.0, 0, 0, 0], [0, 0, 1.0, 0]])
        self["selection"] = np.eye(4)
        A = np.zeros((4, 4, n))
        A[0, 0] = A[1, 1] = A[2, 2] = A[3, 3] = 1.0
        A[0, 1] = A[2, 3] = dt
        self["transition"] = A
        self._qx = np.zeros((4, 4, n))
        self._qx[0, 0], self._qx[0, 1], self._qx[1, 0], self._qx[1, 1] = dt**3 / 3, dt**2 / 2, dt**2 / 2, dt
        self._qy = np.zeros((4, 4, n))
        self._qy[2:4, 2:4] = self._qx[0:2, 0:2]
        self._start = start

    @property
    def param_names(self):
        return ["log_qx", "log_qy", "log_rx", "log_ry"]

    @property
    def start_params(self):
        return np.log(self._start)

    def update(self, params, **kwargs):
        params = super().update(params, **kwargs)
        qx, qy, rx, ry = np.exp(params)
        self["obs_cov"] = np.diag([rx, ry])
        self["state_cov"] = qx * self._qx + qy * self._qy


def read_csv(path):
    t, z = [], []
    with open(path) as f:
        next(f)
        for line in f:
            _, ti, x, y = line.rstrip("\n").split(",")
            t.append(float(ti))
            z.append([float(x) if x else np.nan, float(y) if y else np.nan])
    return np.array(t), np.array(z)


def fit_statsmodels(path, start):
    t0 = time.perf_counter()
    t, z = read_csv(path)
    model = ConstantVelocity(z, t, start)
    res = model.fit(disp=False, maxiter=500)
    seconds = time.perf_counter() - t0
    est = np.exp(res.params)
    return seconds, est, res.mle_retvals.get("converged", None)


def fit_statsmodels_process(path, start):
    """Wall clock of a fresh Python process that imports statsmodels and fits `path`."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, os.path.abspath(__file__), "--statsmodels-only", path,
                    "--start", ",".join(str(v) for v in start)], check=True, capture_output=True)
    return time.perf_counter() - t0


def fit_tether(exe, path, out):
    t0 = time.perf_counter()
    p = subprocess.run([exe, "fit", "kalman", path, "--out", out], capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"tether fit kalman failed ({p.returncode}):\n{p.stderr}")
    j = json.loads(p.stdout.strip().splitlines()[-1])
    # "timing: read X s, fit Y s" on stderr: the part comparable to statsmodels' fit.
    line = next(l for l in p.stderr.splitlines() if l.startswith("timing:"))
    read, fit = (float(w) for w in line.replace(",", " ").split() if w.replace(".", "").isdigit())
    return seconds, j, read + fit


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tether", default="build/bin/tether")
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--runs", type=int, default=5, help="data sets (seeds), one fit each per tool")
    ap.add_argument("--q", default="2000,1000")
    ap.add_argument("--r", default="9,4")
    ap.add_argument("--statsmodels-only", metavar="CSV", help=argparse.SUPPRESS)
    ap.add_argument("--start", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.statsmodels_only:  # the child of fit_statsmodels_process
        start = np.array([float(v) for v in a.start.split(",")])
        seconds, est, _ = fit_statsmodels(a.statsmodels_only, start)
        print(json.dumps({"seconds": seconds, "estimate": est.tolist()}))
        return
    truth = np.array([float(v) for v in (a.q + "," + a.r).split(",")])
    tt, ts, tf, tj, tw, diffs = [], [], [], [], [], []
    with tempfile.TemporaryDirectory() as d:
        for seed in range(1, a.runs + 1):
            csv = os.path.join(d, f"sim{seed}.csv")
            subprocess.run([a.tether, "fit", "simulate", "--q", a.q, "--r", a.r, "--samples",
                            str(a.samples), "--seed", str(seed), "--jitter", "0.2", "--miss",
                            "0.05", "--out", csv], check=True, capture_output=True)
            t_sec, j, t_fit = fit_tether(a.tether, csv, os.path.join(d, f"sim{seed}.yaml"))
            ours = np.array(j["q"] + j["r"])
            # statsmodels starts at the truth: the most favourable start it can get.
            s_sec, theirs, conv = fit_statsmodels(csv, truth)
            tw.append(fit_statsmodels_process(csv, truth))
            tt.append(t_sec)
            tf.append(t_fit)
            tj.append(j["seconds"])
            ts.append(s_sec)
            diffs.append(np.max(np.abs(ours - theirs) / theirs))
            print(f"seed {seed}: tether read+fit {t_fit:.4f} s, command {j['seconds']:.4f} s, wall {t_sec:.3f} s q={ours[:2].round(2)} r={ours[2:].round(4)} | "
                  f"statsmodels {s_sec:.3f} s (process {tw[-1]:.3f} s) q={theirs[:2].round(2)} r={theirs[2:].round(4)} "
                  f"(converged {conv}) | max rel. difference {diffs[-1]:.2e}", flush=True)
    mt, ms, mf, mj, mw = (statistics.median(v) for v in (tt, ts, tf, tj, tw))
    print(f"samples {a.samples}, runs {a.runs}, median seconds: statsmodels read+fit {ms:.3f}; "
          f"tether read+fit {mf:.4f} (ratio {ms / mf:.1f}x, goal >= 50x), whole command in "
          f"process {mj:.4f} ({ms / mj:.1f}x); wall clock of whole processes: statsmodels "
          f"{mw:.3f}, tether {mt:.3f} ({mw / mt:.1f}x); estimates agree to {max(diffs):.1e} "
          f"relative")


if __name__ == "__main__":
    main()
