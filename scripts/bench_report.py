#!/usr/bin/env python3
"""Turns the outputs of scripts/bench.sh into bench/results.json and bench/results.md.

    scripts/bench_report.py --dir WORK --json bench/results.json --md bench/results.md

WORK holds what bench.sh collected: gbench.json (dualhex-bench, Google Benchmark JSON with
aggregates), time_*.txt (/usr/bin/time -v of the Monte Carlo batch and the memory runs),
mc_batch.json (the Monte Carlo batch.json), timestep.json (scripts/timestep_study.py),
machine.json, and, from the callgrind profile, profile_*.md / profile_*.json
(bench/profile_budget.py: instructions per step by component). Only the standard library.

Single-threaded compute ratios (closed loop / bare step, controller step) use the median CPU
time of the benchmark's thread, which a busy machine inflates far less than wall time; the
batch, end-to-end and render figures are wall-clock (what a user waits for), next to the
process's CPU utilisation so that a shortage of cores shows as such.
"""
import argparse
import json
import os
import re


def load(path):
    with open(path) as f:
        return json.load(f)


def parse_time_v(path):
    """/usr/bin/time -v output -> wall_s, user_s, sys_s, max_rss_kb, exit."""
    out = {}
    for line in open(path):
        line = line.strip()
        if line.startswith("Elapsed (wall clock) time"):
            v = line.split(": ", 1)[1].strip()  # [h:]mm:ss.ss
            parts = [float(p) for p in v.split(":")]
            s = 0.0
            for p in parts:
                s = s * 60.0 + p
            out["wall_s"] = s
        elif line.startswith("User time (seconds)"):
            out["user_s"] = float(line.split(": ")[1])
        elif line.startswith("System time (seconds)"):
            out["sys_s"] = float(line.split(": ")[1])
        elif line.startswith("Maximum resident set size (kbytes)"):
            out["max_rss_kb"] = int(line.split(": ")[1])
        elif line.startswith("Exit status"):
            out["exit"] = int(line.split(": ")[1])
    return out


def base_name(name):
    """BM_X/a:1/iterations:15/real_time -> BM_X/a:1"""
    return "/".join(p for p in name.split("/") if p != "real_time" and not p.startswith("iterations:")
                    and not p.startswith("min_time:"))


class GBench:
    def __init__(self, path):
        self.doc = load(path)
        self.median = {}
        self.cv = {}
        for b in self.doc["benchmarks"]:
            name = base_name(b.get("run_name", b["name"]))
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    self.median[name] = b
                elif b.get("aggregate_name") == "cv":
                    self.cv[name] = b
            elif name not in self.median:  # single repetition: no aggregates
                self.median[name] = b

    def get(self, name, key="cpu_time"):
        for n, b in self.median.items():
            if n == name:
                return b[key] if key in b else b.get("counters", {}).get(key)
        return None

    def ns(self, name, key="cpu_time"):
        """A time in ns whatever the case's unit."""
        for n, b in self.median.items():
            if n == name:
                scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
                return b[key] * scale
        return None

    def cv_of(self, name, key="cpu_time"):
        for n, b in self.cv.items():
            if n == name:
                return b.get(key)
        return None


def fmt(x, nd=2):
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if abs(x) >= 1000:
        return "%.0f" % x
    return ("%." + str(nd) + "f") % x


def verdict(ok):
    return "met" if ok else "**missed**"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--md", required=True)
    a = ap.parse_args()
    w = lambda f: os.path.join(a.dir, f)
    g = GBench(w("gbench.json"))
    machine = load(w("machine.json"))

    bare_air = g.ns("BM_BareStep/ground:0")
    bare_gnd = g.ns("BM_BareStep/ground:1")
    cl_air = g.ns("BM_ClosedLoop/ground:0/sensors:0")
    cl_gnd = g.ns("BM_ClosedLoop/ground:1/sensors:0")
    se_air = g.ns("BM_ClosedLoop/ground:0/sensors:1")
    se_gnd = g.ns("BM_ClosedLoop/ground:1/sensors:1")
    cl_samp = g.ns("BM_ClosedLoopWithSampling")
    ctrl = g.ns("BM_ControllerStep/all_loops:0")
    ctrl_all = g.ns("BM_ControllerStep/all_loops:1")
    div = lambda x, y: (x / y) if (x is not None and y) else None
    j1 = g.get("BM_Batch8/j:1", "runs_per_s")
    j2 = g.get("BM_Batch8/j:2", "runs_per_s")
    j1u = g.get("BM_Batch8/j:1", "cpu_util")
    j2u = g.get("BM_Batch8/j:2", "cpu_util")

    render = {}
    naive = {}
    for wh in ("640x480", "1280x720"):
        wd, ht = wh.split("x")
        render[wh] = {}
        for preset, hi in (("fast", 0), ("high", 1)):
            render[wh][preset] = {}
            for label, enc in (("render_only", 0), ("encoded", 1)):
                render[wh][preset][label] = g.get("BM_Render/w:%s/h:%s/high:%d/encode:%d" % (wd, ht, hi, enc), "fps")
        naive[wh] = {
            "model_quality": g.get("BM_NaiveOffscreen/w:%s/h:%s/model_quality:1" % (wd, ht), "fps"),
            "fast_quality": g.get("BM_NaiveOffscreen/w:%s/h:%s/model_quality:0" % (wd, ht), "fps"),
        }

    mc = {}
    if os.path.exists(w("time_mc.txt")):
        t = parse_time_v(w("time_mc.txt"))
        runs = load(w("mc_batch.json"))["runs"] if os.path.exists(w("mc_batch.json")) else []
        n = len(runs)
        cpu = t.get("user_s", 0.0) + t.get("sys_s", 0.0)
        mc = {
            "runs": n,
            "passed": sum(1 for r in runs if r.get("pass")),
            "wall_s": t.get("wall_s"),
            "runs_per_min": 60.0 * n / t["wall_s"] if t.get("wall_s") else None,
            "cpu_s": cpu,
            "cpu_s_per_run": cpu / n if n else None,
            "cpu_util": cpu / t["wall_s"] if t.get("wall_s") else None,
            "idle_2_core_estimate_s": cpu / 2.0,
            "max_rss_kb": t.get("max_rss_kb"),
        }
        # Scaled to 1000 runs if fewer were flown (MC_SAMPLES).
        mc["wall_s_for_1000"] = mc["wall_s"] * 1000.0 / n if n else None

    memory = {}
    for key, f in (("paper_circle_30s", "time_run30.txt"), ("paper_circle_300s", "time_run300.txt"),
                   ("batch_16_j2", "time_batch16.txt")):
        if os.path.exists(w(f)):
            memory[key] = parse_time_v(w(f))

    timestep = load(w("timestep.json")) if os.path.exists(w("timestep.json")) else None

    # The callgrind profile (bench.sh step 5): instructions per step, which the load does not change.
    profiles = {}
    for key in ("bare", "closed_loop", "sensors", "paper_circle"):
        if os.path.exists(w("profile_%s.json" % key)):
            profiles[key] = {"json": load(w("profile_%s.json" % key)), "md": open(w("profile_%s.md" % key)).read()}
    ir = {}
    if profiles:
        bare_ir = profiles.get("bare", {}).get("json", {}).get("simulation_ir_per_step")
        for key in ("closed_loop", "sensors"):
            if key in profiles:
                ir[key + "_ir_per_step"] = profiles[key]["json"]["parts"].get(
                    "`Simulation::step()` (pushes, `mj_step`, divergence check)")
        ir["bare_step_ir_per_step"] = bare_ir
        ir["closed_loop_over_bare_ir"] = div(ir.get("closed_loop_ir_per_step"), bare_ir)
        ir["sensors_over_bare_ir"] = div(ir.get("sensors_ir_per_step"), bare_ir)
        if "paper_circle" in profiles:
            pj = profiles["paper_circle"]["json"]
            ir["paper_circle_process_ir"] = pj["process_ir"]
            ir["paper_circle_ir_per_step"] = pj["process_ir"] / pj["steps"]
            ir["paper_circle_parts_ir_per_step"] = pj["parts"]
            ir["paper_circle_mujoco_own_ir_per_step"] = pj["mujoco_own_ir_per_step"]

    paired = {k: g.get("BM_PairedRatio/ground:%d/sensors:%d" % v, "closed_over_bare")
              for k, v in (("hover", (0, 0)), ("ground", (1, 0)), ("hover_sensors", (0, 1)), ("ground_sensors", (1, 1)))}
    pick = lambda p, x: p if p is not None else x
    results = {
        "machine": machine,
        # Paired (alternating blocks, one thread) where available; the separate cases as a check.
        "closed_loop_over_bare_step": pick(paired["hover"], div(cl_air, bare_air)),
        "closed_loop_over_bare_step_ground": pick(paired["ground"], div(cl_gnd, bare_gnd)),
        "sensors_over_bare_step": pick(paired["hover_sensors"], div(se_air, bare_air)),
        "sensors_over_bare_step_ground": pick(paired["ground_sensors"], div(se_gnd, bare_gnd)),
        "separate_cases": {
            "closed_loop_over_bare_step": div(cl_air, bare_air),
            "closed_loop_over_bare_step_ground": div(cl_gnd, bare_gnd),
            "sensors_over_bare_step": div(se_air, bare_air),
            "sensors_over_bare_step_ground": div(se_gnd, bare_gnd),
        },
        "closed_loop_with_trace_sampling_over_bare_step": div(cl_samp, bare_air),
        "bare_step_ns": bare_air,
        "bare_step_ground_ns": bare_gnd,
        "closed_loop_step_ns": cl_air,
        "closed_loop_step_ground_ns": cl_gnd,
        "sensors_step_ns": se_air,
        "sensors_step_ground_ns": se_gnd,
        "closed_loop_with_trace_sampling_step_ns": cl_samp,
        "controller_step_ns": ctrl,
        "controller_step_all_loops_ns": ctrl_all,
        "paper_circle_sim_s_per_wall_s": g.get("BM_PaperCircle", "sim_s_per_wall_s"),
        "paper_circle_sim_s_per_cpu_s": g.get("BM_PaperCircle", "sim_s_per_cpu_s"),
        "batch_j1_runs_per_s": j1,
        "batch_j2_runs_per_s": j2,
        "batch_j2_over_j1": div(j2, j1),
        "batch_j1_cpu_util": j1u,
        "batch_j2_cpu_util": j2u,
        "monte_carlo_1000_wall_s": mc.get("wall_s_for_1000"),
        "monte_carlo": mc,
        "render_fps": render,
        "naive_offscreen_fps": naive,
        "high_over_naive": {wh: div(render[wh]["high"]["render_only"], naive[wh]["model_quality"]) for wh in render},
        "memory": memory,
        "timestep_study": timestep,
        "instructions": ir,
        "notes": "Step times are the median CPU time of the benchmark thread over repetitions (ns per 1 ms "
                 "physics step); fps, runs/s and sim s / wall s are wall clock. Load average in machine.",
    }
    with open(a.json, "w") as f:
        json.dump(results, f, indent=2)

    L = []
    m = machine
    L.append("# dualhex benchmarks\n")
    L.append("Machine: %s, %s cores (nproc), MuJoCo %s, %s build, commit %s, %s." % (
        m.get("cpu_model"), m.get("nproc"), m.get("mujoco"), m.get("build_type"), m.get("commit"), m.get("date")))
    L.append("Load average (1, 5, 15 min) at start: %s; at end: %s -- other work shares these cores, so "
             "wall-clock figures are lower than on an idle machine; step costs are CPU time.\n" % (
                 m.get("load_start"), m.get("load_end")))
    L.append("Reproduce: `%s`\n" % m.get("command"))
    L.append("Where each step's instructions go, and what that leaves to gain: `bench/profile.md` (method, "
             "commands, budget before and after issue 17's changes); this run's own profile is at the end. "
             "The MuJoCo 2.2.2 / 4.0.1 side by side of 2026-12-15: `bench/results-2.2.2-vs-4.0.1.md`.\n")
    # Issue 17's targets, each with the figure that decides it.
    pc = results["paper_circle_sim_s_per_wall_s"]
    r_j = div(j2, j1)
    mcw = mc.get("wall_s_for_1000") if mc else None
    fe = render["1280x720"]["fast"]["encoded"]
    hi_cost = div(naive["1280x720"]["model_quality"], render["1280x720"]["high"]["render_only"])
    r_cl, r_se = results["closed_loop_over_bare_step"], results["sensors_over_bare_step"]
    L.append("## Issue 17's targets\n")
    L.append("| target | this run | verdict |")
    L.append("|---|---|---|")
    irs = lambda k: (" (instructions: %s)" % fmt(ir.get(k))) if ir.get(k) else ""
    L.append("| closed loop (plugin, rotors, controller) <= 1.15x the bare `mj_step` (paired CPU time) | %s%s | %s |" % (
        fmt(r_cl), irs("closed_loop_over_bare_ir"), verdict(r_cl is not None and r_cl <= 1.15)))
    L.append("| with sensors and estimator <= 1.3x | %s%s | %s |" % (
        fmt(r_se), irs("sensors_over_bare_ir"), verdict(r_se is not None and r_se <= 1.3)))
    L.append("| paper circle end to end >= 260 sim s / wall s on one core (issue 17's peers on this machine: RotorPy 8.6, "
             "gym-pybullet-drones 79) | %s (%s sim s / CPU s) | %s |" % (
                 fmt(pc, 1), fmt(results["paper_circle_sim_s_per_cpu_s"], 1), verdict(pc is not None and pc >= 260)))
    L.append("| 1000-run Monte Carlo <= 60 s wall on 2 cores | %s s%s | %s |" % (
        fmt(mcw, 0), " (scaled from %d runs)" % mc["runs"] if mc and mc.get("runs") and mc["runs"] != 1000 else "",
        verdict(mcw is not None and mcw <= 60)))
    L.append("| batch -j2 / -j1 >= 1.85 | %s (CPU util -j2: %s) | %s |" % (fmt(r_j), fmt(j2u), verdict(r_j is not None and r_j >= 1.85)))
    L.append("| 1280x720 fast preset end to end (encoding included) >= 30 fps | %s | %s |" % (
        fmt(fe, 1), verdict(fe is not None and fe >= 30)))
    L.append("| high preset <= 1.15x the cost of MuJoCo's own offscreen loop at the same quality (1280x720) | %s | %s |" % (
        fmt(hi_cost), verdict(hi_cost is not None and hi_cost <= 1.15)))
    L.append("\nWall-clock figures depend on the load (above); a target missed at a load above 2 says little, the "
             "instruction counts and `bench/profile.md` say where the floor is.\n")
    L.append("## Per step (1 ms of simulated time)\n")
    L.append("| case | ns / step (CPU) | / bare step | / bare step, paired | target |")
    L.append("|---|---|---|---|---|")
    r0 = results["closed_loop_over_bare_step"]
    rows = [
        ("bare `mj_step`, airborne (no plugin, constant commands)", bare_air, bare_air, None, ""),
        ("bare `mj_step`, standing on the floor", bare_gnd, bare_gnd, None, ""),
        ("closed loop, hover (plugin + rotors + controller, ideal sensing)", cl_air, bare_air, paired["hover"],
         "<= 1.15: %s" % verdict(r0 is not None and r0 <= 1.15)),
        ("closed loop, standing, rotors idle (vs bare standing)", cl_gnd, bare_gnd, paired["ground"], ""),
        ("closed loop + sensors and estimator, hover", se_air, bare_air, paired["hover_sensors"], ""),
        ("closed loop + sensors and estimator, standing (vs bare standing)", se_gnd, bare_gnd, paired["ground_sensors"], ""),
        ("closed loop, hover + trace sample every 10th step (as run_scenario)", cl_samp, bare_air, None, ""),
        ("controller step alone (1 ms cadence: frame every call, attitude 1/2, position 1/5)", ctrl, bare_air, None, ""),
        ("controller step alone, all three loops every call", ctrl_all, bare_air, None, ""),
    ]
    for name, v, ref, pr, tgt in rows:
        L.append("| %s | %s | %s | %s | %s |" % (name, fmt(v, 0), fmt(div(v, ref)), fmt(pr) if pr is not None else "",
                                                tgt))
    L.append("")
    L.append("## Runs\n")
    L.append("| case | result | target |")
    L.append("|---|---|---|")
    L.append("| paper circle end to end (run_scenario, trace + summary) | %s sim s / wall s, %s sim s / CPU s | |" % (
        fmt(results["paper_circle_sim_s_per_wall_s"], 1), fmt(results["paper_circle_sim_s_per_cpu_s"], 1)))
    L.append("| batch of 8 (5 s runs), -j1 | %s runs/s (CPU util %s) | |" % (fmt(j1), fmt(j1u)))
    L.append("| batch of 8 (5 s runs), -j2 | %s runs/s (CPU util %s) | |" % (fmt(j2), fmt(j2u)))
    r = div(j2, j1)
    L.append("| -j2 / -j1 throughput | %s | >= 1.85: %s |" % (fmt(r), verdict(r is not None and r >= 1.85)))
    if mc:
        L.append("| Monte Carlo: %d paper circles, `dualhex-sim batch -j 2 --no-trace` | %s s wall (%s runs/min), %d passed; "
                 "CPU %s s = %s s per run, util %s; idle 2 cores: ~%s s | <= 60 s: %s |" % (
                     mc["runs"], fmt(mc["wall_s"], 1), fmt(mc["runs_per_min"], 1), mc["passed"], fmt(mc["cpu_s"], 0),
                     fmt(mc["cpu_s_per_run"], 3), fmt(mc["cpu_util"]), fmt(mc["idle_2_core_estimate_s"], 0),
                     verdict(mc["wall_s_for_1000"] is not None and mc["wall_s_for_1000"] <= 60)))
    L.append("")
    L.append("## Rendering (frames per wall second; OSMesa software GL, chase camera)\n")
    L.append("| size | fast | fast + H.264 | high | high + H.264 | MuJoCo naive, model quality | naive, fast quality | high / naive |")
    L.append("|---|---|---|---|---|---|---|---|")
    for wh in render:
        rr = render[wh]
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            wh, fmt(rr["fast"]["render_only"], 1), fmt(rr["fast"]["encoded"], 1), fmt(rr["high"]["render_only"], 1),
            fmt(rr["high"]["encoded"], 1), fmt(naive[wh]["model_quality"], 1), fmt(naive[wh]["fast_quality"], 1),
            fmt(results["high_over_naive"][wh])))
    L.append("\nTargets: fast 1280x720 end to end >= 30 fps (the video's own rate): %s (%s fps); the high preset at most "
             "1.15x the cost of MuJoCo's naive loop at model quality (naive fps / high fps): %s (%s). (\"high / naive\" "
             "above is the fps ratio; issue 17 withdrew the earlier \"high >= 2x naive\".)" % (
                 verdict(fe is not None and fe >= 30), fmt(fe, 1), verdict(hi_cost is not None and hi_cost <= 1.15),
                 fmt(hi_cost)))
    L.append("")
    if memory:
        L.append("## Memory (peak RSS, /usr/bin/time -v)\n")
        L.append("| run | peak RSS (MB) | wall (s) |")
        L.append("|---|---|---|")
        for k, v in memory.items():
            L.append("| %s | %s | %s |" % (k, fmt(v.get("max_rss_kb", 0) / 1024.0, 1), fmt(v.get("wall_s"), 1)))
        L.append("")
    if timestep:
        L.append("## Timestep study (paper circle; dt = 2 ms runs the frame loop at 500 Hz)\n")
        L.append("| dt (ms) | frame loop (Hz) | max diff from 0.25 ms, whole trace (mm) | at t (s) | from t = 2 s (mm) | "
                 "after settle (mm) | position RMS (mm) | pass | CPU (s) | sim s / CPU s |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for t in timestep["runs"]:
            L.append("| %g | %g | %.3f | %.2f | %.3f | %.3f | %.3f | %s | %.2f | %.0f |" % (
                t["dt_ms"], t["frame_rate_hz"], t["max_position_diff_from_finest_mm"], t["max_position_diff_at_s"],
                t["max_position_diff_from_2s_mm"], t["max_position_diff_after_settle_mm"], t["position_rms_mm"],
                "yes" if t["pass"] else "no", t["cpu_s"], t["sim_s_per_cpu_s"]))
        c = timestep["largest_dt_within_1mm_ms"]
        L.append("\nLargest dt within 1 mm of the finest: whole trace %s ms; from t = 2 s %s ms; after settle %s ms." % (
            c.get("whole_trace"), c.get("from_2s"), c.get("after_settle")))
        L.append("")
    if profiles:
        L.append("## Profile of this build (callgrind, instructions per 1 ms step)\n")
        L.append("Inclusive instruction counts (Ir) per step, divided by the steps of each run (`bench/profile_budget.py`); "
                 "indented rows are part of the row above. `bench/profile.md` explains the method.\n")
        for key in ("bare", "closed_loop", "sensors", "paper_circle"):
            if key in profiles:
                L.append(profiles[key]["md"].strip() + "\n")
    with open(a.md, "w") as f:
        f.write("\n".join(L) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
