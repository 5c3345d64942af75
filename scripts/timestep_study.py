#!/usr/bin/env python3
"""Timestep study (issue 7): the paper circle at dt = 0.25, 0.5, 1 and 2 ms.

For each dt: fly scenarios/paper_circle.xml with the timestep replaced (and, at 2 ms,
frame_rate="500": the frame loops cannot run faster than the physics, so at dt = 2 ms the
controller's 1 kHz frame loop drops to 500 Hz -- the 2 ms case changes the controller too),
read trace.csv (100 Hz rows, at the same times for every dt) and report the largest distance
between its position and the finest run's -- over the whole trace (and when it happens), from
t = 2 s (airborne: the take-off from the floor is over) and after the 10 s settle (where the
metrics start) -- the position RMS metric, and the cost (CPU and wall seconds of the
dualhex-sim process, simulated seconds per CPU second).

    scripts/timestep_study.py [--sim build/apps/dualhex-sim] [--out DIR] [--json FILE]

Prints a markdown table; --json writes the numbers. Only the standard library.
"""
import argparse
import csv
import json
import math
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DTS_MS = [0.25, 0.5, 1.0, 2.0]
AIRBORNE_S = 2.0   # the take-off from the floor is over (lift-off within the first ~1.2 s)
SETTLE_S = 10.0    # paper_circle.xml's settle_time


def scenario_text(dt_ms):
    src = open(os.path.join(ROOT, "scenarios", "paper_circle.xml")).read()
    src = src.replace('file="../models/scene.xml"', 'file="%s"' % os.path.join(ROOT, "models", "scene.xml"))
    src, n = re.subn(r'timestep="[^"]*"', 'timestep="%g"' % (dt_ms / 1000.0), src, count=1)
    assert n == 1, "paper_circle.xml has no timestep attribute"
    if 1000.0 / dt_ms < 1000.0:  # frame loop at most one tick per physics step
        rate = 1000.0 / dt_ms
        src = src.replace("</reference>",
                          '</reference>\n  <controller frame_rate="%g" attitude_rate="%g"/>' % (rate, min(500.0, rate)), 1)
    return src


def read_positions(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[round(float(r["t"]), 6)] = (float(r["x"]), float(r["y"]), float(r["z"]))
    return rows


def run(sim, dt_ms, workdir):
    scen = os.path.join(workdir, "paper_circle_dt%g.xml" % dt_ms)
    with open(scen, "w") as f:
        f.write(scenario_text(dt_ms))
    out = os.path.join(workdir, "dt%g" % dt_ms)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run([sim, "run", scen, "--out", out], capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in (0, 1):
        sys.exit("dualhex-sim failed at dt=%g ms: %s" % (dt_ms, p.stderr))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    summary = json.load(open(os.path.join(out, "summary.json")))
    return {
        "dt_ms": dt_ms,
        "frame_rate_hz": min(1000.0, 1000.0 / dt_ms),
        "pass": summary.get("pass"),
        "position_rms_mm": 1000.0 * summary["metrics"]["position_rms_m"],
        "steps": summary.get("steps"),
        "cpu_s": cpu,
        "wall_s": wall,
        "positions": read_positions(os.path.join(out, "trace.csv")),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", default=os.path.join(ROOT, "build", "apps", "dualhex-sim"))
    ap.add_argument("--out", default=None, help="keep the runs here (default: a temporary folder)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    workdir = a.out or tempfile.mkdtemp(prefix="dualhex-timestep.")
    os.makedirs(workdir, exist_ok=True)
    results = [run(a.sim, dt, workdir) for dt in DTS_MS]
    finest = results[0]["positions"]
    for r in results:
        common = sorted(t for t in r["positions"] if t in finest)
        diffs = [(math.sqrt(sum((r["positions"][t][k] - finest[t][k]) ** 2 for k in range(3))), t) for t in common]
        worst = max(diffs)
        r["max_position_diff_from_finest_mm"] = 1000.0 * worst[0]
        r["max_position_diff_at_s"] = worst[1]
        r["max_position_diff_from_2s_mm"] = 1000.0 * max(d for d, t in diffs if t >= AIRBORNE_S)
        r["max_position_diff_after_settle_mm"] = 1000.0 * max(d for d, t in diffs if t >= SETTLE_S)
        r["rows_compared"] = len(common)
        r["steps_per_cpu_s"] = r["steps"] / r["cpu_s"] if r["cpu_s"] > 0 else float("nan")
        r["sim_s_per_cpu_s"] = 30.0 / r["cpu_s"] if r["cpu_s"] > 0 else float("nan")
        del r["positions"]
    def largest(key):
        ok = [r["dt_ms"] for r in results if r[key] <= 1.0]
        return max(ok) if ok else None
    chosen = {"whole_trace": largest("max_position_diff_from_finest_mm"),
              "from_2s": largest("max_position_diff_from_2s_mm"),
              "after_settle": largest("max_position_diff_after_settle_mm")}
    print("| dt (ms) | frame loop (Hz) | max diff from 0.25 ms, whole trace (mm) | at t (s) | from t = 2 s (mm) "
          "| after settle (mm) | position RMS (mm) | pass | CPU (s) | wall (s) | sim s / CPU s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        print("| %g | %g | %.3f | %.2f | %.3f | %.3f | %.4f | %s | %.2f | %.2f | %.0f |" % (
            r["dt_ms"], r["frame_rate_hz"], r["max_position_diff_from_finest_mm"], r["max_position_diff_at_s"],
            r["max_position_diff_from_2s_mm"], r["max_position_diff_after_settle_mm"], r["position_rms_mm"],
            "yes" if r["pass"] else "no", r["cpu_s"], r["wall_s"], r["sim_s_per_cpu_s"]))
    print("\nlargest dt within 1 mm of the finest: whole trace %s ms, from t = 2 s %s ms, after settle %s ms"
          % (chosen["whole_trace"], chosen["from_2s"], chosen["after_settle"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"runs": results, "largest_dt_within_1mm_ms": chosen}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
