#!/usr/bin/env python3
"""Per-step instruction budget from a callgrind profile (issue 17, bench/profile.md).

    bench/profile_budget.py CALLGRIND_OUT [--per FUNCTION] [--steps N] [--label TEXT] [--json FILE]

Reads `callgrind_annotate --inclusive=yes --tree=caller` of the file and prints a Markdown
table: the inclusive instructions (Ir) of each part of a dualhex step, divided by the number
of steps. The step count is --steps, or the calls of --per (default Simulation::step(),
which a paper-circle run makes 30,000 times and a dualhex-bench case once per iteration).

Shares are inclusive and nested (indented rows are part of the row above); a function that
several parts call is split by caller (e.g. slipstream_interference from the plant's
VehicleAero::apply and from the controller's predicted_interference). Instruction counts do
not depend on the machine's load: these are the figures to compare between commits.
"""
import argparse
import json
import re
import subprocess
import sys

LINE = re.compile(r"^\s*([\d,]+)\s+\([^)]*\)\s+([<*>])\s+(.*?)(?:\s+\((\d[\d,]*)x\))?\s+\[[^\]]*\]\s*$")


def parse(path):
    """Inclusive Ir per function name, and (caller, callee) -> (Ir, calls)."""
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--tree=caller", "--threshold=100", path],
                         check=True, capture_output=True, text=True).stdout
    incl, edges = {}, {}
    callers = []
    for line in out.splitlines():
        if not line.strip():
            callers = []
            continue
        m = LINE.match(line)
        if not m:
            continue
        ir = int(m.group(1).replace(",", ""))
        name = m.group(3).split(":", 1)[-1] if ":" in m.group(3) else m.group(3)
        calls = int(m.group(4).replace(",", "")) if m.group(4) else 0
        if m.group(2) == "<":
            callers.append((name, ir, calls))
        elif m.group(2) == "*":
            incl[name] = max(incl.get(name, 0), ir)
            for c, cir, ccalls in callers:
                a, b = edges.get((c, name), (0, 0))
                edges[(c, name)] = (a + cir, b + ccalls)
            callers = []
    return incl, edges


def find(table, pattern):
    """Sum over the entries whose name matches the regex pattern (names: full C++ signatures)."""
    rx = re.compile(pattern)
    return sum(v for k, v in table.items() if rx.search(k))


def edge(edges, caller, callee):
    rc, re_ = re.compile(caller), re.compile(callee)
    return sum(v[0] for (a, b), v in edges.items() if rc.search(a) and re_.search(b))


def calls_to(edges, callee):
    rx = re.compile(callee)
    return sum(v[1] for (a, b), v in edges.items() if rx.search(b))


# (indent, label, how): how is ("f", regex) for a function's inclusive cost or
# ("e", caller regex, callee regex) for the cost of the calls from one caller.
# First table: where the run's instructions go, by caller (what the runner calls).
RUN_ROWS = [
    (0, "`Simulation::step()` (pushes, `mj_step`, divergence check)", ("f", r"Simulation::step\(\)")),
    (0, "`Simulation::sample()` (trace sample)", ("f", r"Simulation::sample\(\)")),
    (1, "its `mj_forward`", ("e", r"guarded_forward|Simulation::sample", r"^mj_forward$")),
    (0, "`TraceWriter` (trace.csv formatting and writing)", ("f", r"TraceWriter::write")),
    (0, "metrics (`MetricsAccumulator`)", ("f", r"MetricsAccumulator::(add|finish)")),
    (0, "`FlightMonitor`", ("f", r"FlightMonitor::add")),
]
# Second table: the simulation itself (every mj_step and mj_forward together), by component.
PLUGIN = r"Glue<dualhex::plugin::VehiclePlugin>::(compute|advance|act_dot)"
SIM_ROWS = [
    (0, "plugin PASSIVE/ACTUATOR/SENSOR compute (`Glue::compute`)", ("f", r"Glue<dualhex::plugin::VehiclePlugin>::compute")),
    (1, "controller (`VehiclePlugin::run_controller`)", ("f", r"VehiclePlugin::run_controller")),
    (2, "`Controller::step`", ("f", r"control::Controller::step\(")),
    (3, "of which `predicted_interference` (the controller's wake model)", ("f", r"predicted_interference")),
    (2, "sensor models + estimator (`VehiclePlugin::sense`)", ("f", r"VehiclePlugin::sense\(")),
    (3, "sensor sampling (`SensorSuite::sample`: IMUs, UWB)", ("f", r"SensorSuite::sample\(")),
    (3, "`Estimator::step`", ("f", r"Estimator::step\(")),
    (3, "`Estimator::output`", ("f", r"Estimator::output\(")),
    (3, "`Estimator::tilts`", ("f", r"Estimator::tilts\(")),
    (1, "aerodynamics (`VehicleAero::apply`)", ("f", r"VehicleAero::apply\(")),
    (2, "slipstream interference (wake integration, 9 wakes)", ("e", r"VehicleAero::apply", r"slipstream_interference")),
    (2, "inflow factor (`inflow_thrust_factor`, 6 rotors)", ("e", r"VehicleAero::apply", r"inflow_thrust_factor")),
    (2, "`mj_applyFT` (H-forces, torques, drag; before they were summed per body)", ("e", r"VehicleAero::apply", r"^mj_applyFT")),
    (2, "`mj_objectVelocity`", ("e", r"VehicleAero::apply", r"^mj_objectVelocity")),
    (1, "propulsion solve (`RotorSet::solve`: ESC, motor, battery)", ("f", r"RotorSet::solve\(")),
    (1, "gyroscopic reactions (`RotorSet::apply_reactions`)", ("f", r"RotorSet::apply_reactions")),
    (1, "the forces summed per body, one `mj_applyFT` each (`BodyWrenches::apply`)", ("f", r"BodyWrenches::apply\(")),
    (1, "plugin sensors (`compute_sensors`)", ("f", r"VehiclePlugin::compute_sensors")),
    (0, "plugin advance (`Glue::advance`: rotors, battery, wind)", ("f", r"Glue<dualhex::plugin::VehiclePlugin>::advance")),
    (1, "wind (`wind_step`)", ("f", r"control::wind_step\(")),
    (1, "`RotorSet::advance`", ("f", r"RotorSet::advance\(")),
    (0, "of all the above: normal deviates (`rng_normal`: sensor noise, ESC telemetry jitter, turbulence)",
     ("f", r"control::rng_normal\(")),
]


def table(rows, incl, edges, steps, ref, out):
    for indent, label, how in rows:
        ir = find(incl, how[1]) if how[0] == "f" else edge(edges, how[1], how[2])
        if ir == 0:
            continue
        out[label] = ir / steps
        pad = "&nbsp;&nbsp;" * indent + ("- " if indent else "")
        print(f"| {pad}{label} | {ir / steps:,.0f} | {100.0 * ir / steps / ref:.1f} % |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("profile")
    ap.add_argument("--per", default=r"Simulation::step\(\)", help="regex of the function whose calls are the steps")
    ap.add_argument("--steps", type=int, help="divide by this instead of the calls of --per")
    ap.add_argument("--label", default="")
    ap.add_argument("--json", help="also write the figures (Ir per step by part) to this file")
    ap.add_argument("--mujoco-only", action="store_true",
                    help="a model without the plugin (BM_BareStep): only the simulation's total")
    a = ap.parse_args()
    incl, edges = parse(a.profile)
    steps = a.steps or calls_to(edges, a.per)
    if not steps:
        sys.exit(f"profile_budget: no calls of {a.per} in {a.profile}")
    total = find(incl, r"^PROGRAM TOTALS$") or max(incl.values())
    run = find(incl, a.per) + find(incl, r"Simulation::sample\(\)") + find(incl, r"TraceWriter::write") \
        + find(incl, r"MetricsAccumulator::(add|finish)") + find(incl, r"FlightMonitor::add")
    print(f"{a.label}: {steps} steps; Ir per step (inclusive), whole process {total:,} Ir = {total / steps:,.0f} per step\n")
    figures = {"steps": steps, "process_ir": total, "run_ir_per_step": run / steps, "parts": {}}
    if a.mujoco_only:
        sim = find(incl, r"^mj_step$")
        figures["simulation_ir_per_step"] = figures["mujoco_own_ir_per_step"] = sim / steps
        print(f"| the simulation | Ir / step |\n|---|---|\n| `mj_step`, all of it (MuJoCo's own) | {sim / steps:,.0f} |")
        if a.json:
            with open(a.json, "w") as f:
                json.dump(figures, f, indent=2)
        return
    if run:
        print("| part of the run | Ir / step | share |")
        print("|---|---|---|")
        table(RUN_ROWS, incl, edges, steps, run / steps, figures["parts"])
    # The simulation: every mj_step, and the samples' mj_forward (which run the plugin too).
    fwd = edge(edges, r"guarded_forward|Simulation::sample", r"^mj_forward$")
    sim = find(incl, r"^mj_step$") + fwd
    own = sim - find(incl, PLUGIN)
    print(f"\n| the simulation (`mj_step` + the samples' `mj_forward`) | Ir / step | share |")
    print("|---|---|---|")
    print(f"| all of it | {sim / steps:,.0f} | 100.0 % |")
    print(f"| MuJoCo's own stages (less the plugin's callbacks) | {own / steps:,.0f} | {100.0 * own / sim:.1f} % |" if sim else "")
    figures["simulation_ir_per_step"] = sim / steps
    figures["mujoco_own_ir_per_step"] = own / steps
    table(SIM_ROWS, incl, edges, steps, (sim / steps) or 1.0, figures["parts"])
    if a.json:
        with open(a.json, "w") as f:
            json.dump(figures, f, indent=2)

if __name__ == "__main__":
    main()
