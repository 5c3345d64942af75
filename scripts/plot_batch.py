#!/usr/bin/env python3
"""Summary figure of a dualhex batch or sweep: reads DIR/batch.csv (and DIR/batch.json
for the swept parameter names, when present) and writes DIR/batch_summary.png with

  - the distribution of the metric across the runs (histogram, passed and failed stacked),
  - the metric of every run, coloured by pass/fail (the pass/fail of each run),
  - for each swept parameter, the metric against the parameter's value, coloured by
    pass/fail.

Usage:
    .venv/bin/python scripts/plot_batch.py DIR [--metric NAME] [--out FILE]

The metric defaults to position_rms_m (any metric column of batch.csv works; metrics in
metres are drawn in mm). The figure is 1320 px wide and 110 * (4 + 3.6 * ceil(P / 2)) px
high for P swept parameters (440 px + 396 px per row of two parameter plots).
Run it with the project environment: .venv/bin/python (scripts/setup.sh installs matplotlib and numpy there).
Exit status: 0 on success, 2 on a missing or malformed input (the message names the file
and the column).
"""

import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting import DPI, plt, save  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

WIDTH_IN = 12.0
TOP_ROW_IN = 4.0
PARAM_ROW_IN = 3.6
PASS_COLOR, FAIL_COLOR = "C2", "C3"
# Columns of batch.csv that are neither parameters nor metrics.
FIXED = ["index", "name", "scenario", "vehicle", "seed", "pass", "status"]


class InputError(Exception):
    """A problem with the input files; reported as a message and exit 2."""


def figure_size_px(n_params):
    """(width, height) in pixels of batch_summary.png for n_params swept parameters."""
    rows = int(math.ceil(n_params / 2.0))
    return int(round(WIDTH_IN * DPI)), int(round((TOP_ROW_IN + PARAM_ROW_IN * rows) * DPI))


def read_batch(directory):
    path = os.path.join(directory, "batch.csv")
    if not os.path.isfile(path):
        raise InputError("%s: file not found (is %s a dualhex-sim batch output folder?)" % (path, directory))
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise InputError("%s: file is empty (no header line)" % path)
        rows = [r for r in reader if r and any(c.strip() for c in r)]
    for col in ("name", "pass"):
        if col not in header:
            raise InputError("%s: missing column %r" % (path, col))
    for i, r in enumerate(rows, start=2):
        if len(r) != len(header):
            raise InputError("%s: line %d has %d fields, the header %d" % (path, i, len(r), len(header)))
    if not rows:
        raise InputError("%s: no runs (no data rows)" % path)

    # Swept parameters: batch.json's param_names, else the columns between seed and pass.
    params = None
    jpath = os.path.join(directory, "batch.json")
    if os.path.isfile(jpath):
        try:
            with open(jpath) as f:
                names = json.load(f).get("param_names")
            if isinstance(names, list) and all(isinstance(n, str) for n in names):
                params = names
        except (OSError, ValueError, AttributeError) as e:
            print("plot_batch: warning: ignoring %s: %s" % (jpath, e), file=sys.stderr)
    if params is None:
        lo = header.index("seed") + 1 if "seed" in header else 0
        params = header[lo : header.index("pass")]
    for p in params:
        if p not in header:
            raise InputError("%s: missing column %r (a swept parameter of batch.json)" % (path, p))

    cols = {h: [r[i].strip() for r in rows] for i, h in enumerate(header)}
    for i, v in enumerate(cols["pass"], start=2):
        if v not in ("true", "false"):
            raise InputError("%s: line %d: column 'pass': %r is not true or false" % (path, i, v))
    return path, header, cols, params


def numbers(path, cols, name):
    """Column name as floats; empty cells (runs that did not fly) become NaN."""
    out = []
    for i, v in enumerate(cols[name], start=2):
        if v == "":
            out.append(float("nan"))
            continue
        try:
            out.append(float(v))
        except ValueError:
            raise InputError("%s: line %d: column %r: %r is not a number" % (path, i, name, v))
    return np.array(out)


def metric_scale(metric):
    """(factor, label, unit) for drawing the metric: metres as mm, others as they are."""
    if metric.endswith("_m"):
        return 1000.0, "%s [mm]" % metric[: -len("_m")].replace("_", " "), "mm"
    for suffix, unit in (("_m_s", "m/s"), ("_deg", "deg"), ("_s", "s")):
        if metric.endswith(suffix):
            return 1.0, "%s [%s]" % (metric[: -len(suffix)].replace("_", " "), unit), unit
    return 1.0, metric.replace("_", " "), ""


def pass_fail_legend(ax):
    ax.legend(handles=[Patch(color=PASS_COLOR, label="passed"), Patch(color=FAIL_COLOR, label="failed")],
              loc="best", fontsize="small")


def maybe_log(ax, values, axis="y"):
    v = values[np.isfinite(values) & (values > 0)]
    if v.size >= 2 and v.max() / v.min() > 100.0:
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")


def plot(directory, metric, out_path):
    path, header, cols, params = read_batch(directory)
    if metric not in header:
        metrics = [h for h in header if h not in FIXED and h not in params]
        raise InputError("%s: missing column %r; metric columns: %s" % (path, metric, ", ".join(metrics)))
    scale, label, unit = metric_scale(metric)
    y = numbers(path, cols, metric) * scale
    passed = np.array([v == "true" for v in cols["pass"]])
    names = cols["name"]
    n, n_pass = len(names), int(passed.sum())
    flown = np.isfinite(y)

    w_px, h_px = figure_size_px(len(params))
    fig = plt.figure(figsize=((w_px + 0.5) / DPI, (h_px + 0.5) / DPI))  # +0.5: Agg truncates
    rows = 1 + int(math.ceil(len(params) / 2.0))
    heights = [TOP_ROW_IN] + [PARAM_ROW_IN] * (rows - 1)
    grid = fig.add_gridspec(rows, 2, height_ratios=heights)
    scenario = sorted(set(cols.get("scenario", [])))
    title = "batch %s: %d runs, %d passed, %d failed" % (
        os.path.basename(os.path.normpath(directory)) or directory, n, n_pass, n - n_pass)
    if scenario:
        title += "  |  scenario%s %s" % ("s" if len(scenario) > 1 else "", ", ".join(scenario[:3]) +
                                         (", ..." if len(scenario) > 3 else ""))
    if (~flown).any():
        title += "  |  %d without %s" % (int((~flown).sum()), metric)
    fig.suptitle(title)

    # Distribution.
    ax = fig.add_subplot(grid[0, 0])
    finite = y[flown]
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        if hi <= lo:
            lo, hi = lo - 0.5 * max(abs(lo), 1e-9), hi + 0.5 * max(abs(hi), 1e-9)
        bins = np.linspace(lo, hi, max(5, min(30, int(math.ceil(math.sqrt(finite.size))) * 2)) + 1)
        ax.hist([y[flown & passed], y[flown & ~passed]], bins=bins, stacked=True,
                color=[PASS_COLOR, FAIL_COLOR], label=["passed", "failed"], edgecolor="white")
        med = float(np.median(finite))
        ax.axvline(med, color="k", ls="--", lw=1.0, label="median %.3g %s" % (med, unit))
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title("distribution of %s across the runs" % metric, fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")

    # Per run.
    ax = fig.add_subplot(grid[0, 1])
    x = np.arange(n)
    heights_run = np.where(flown, y, 0.0)
    ax.bar(x, heights_run, color=[PASS_COLOR if p else FAIL_COLOR for p in passed])
    if n <= 30:
        ticks = list(names)
        if 1 <= len(params) <= 2:  # the parameter values say more than the sample number
            values = [numbers(path, cols, p) for p in params]
            ticks = ["%s (%s)" % (nm, ", ".join("%.4g" % v[i] for v in values)) for i, nm in enumerate(names)]
        ax.set_xticks(x)
        ax.set_xticklabels(ticks, rotation=60, ha="right", fontsize="x-small")
        if 1 <= len(params) <= 2:
            ax.set_xlabel("run (%s)" % ", ".join(params), fontsize="small")
    else:
        ax.set_xlabel("run (index in batch.csv)")
    for i in np.flatnonzero(~flown):  # runs that did not fly (bad input) or have no value
        ax.text(x[i], 0, "n/a", color=FAIL_COLOR, ha="center", va="bottom", fontsize="x-small")
    ax.set_ylabel(label)
    maybe_log(ax, y)
    ax.set_title("pass/fail per run", fontsize="medium")
    ax.grid(True, axis="y", alpha=0.3)
    pass_fail_legend(ax)

    # Metric against each swept parameter.
    for k, p in enumerate(params):
        ax = fig.add_subplot(grid[1 + k // 2, k % 2])
        v = numbers(path, cols, p)
        ok = np.isfinite(v) & flown
        ax.scatter(v[ok & passed], y[ok & passed], color=PASS_COLOR, s=22, label="passed", zorder=3)
        ax.scatter(v[ok & ~passed], y[ok & ~passed], color=FAIL_COLOR, marker="x", s=28, label="failed", zorder=3)
        ax.set_xlabel(p)
        ax.set_ylabel(label)
        ax.set_title("%s against %s" % (metric, p), fontsize="medium")
        maybe_log(ax, y[ok])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.45 * DPI / h_px))  # room for the title
    save(fig, out_path)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Summary figure of a dualhex batch (DIR/batch.csv).")
    ap.add_argument("dir", metavar="DIR", help="batch or merged sweep output folder (batch.csv, batch.json)")
    ap.add_argument("--metric", default="position_rms_m", help="metric column to plot (default position_rms_m)")
    ap.add_argument("--out", metavar="FILE", help="output PNG (default DIR/batch_summary.png)")
    args = ap.parse_args(argv)
    try:
        plot(args.dir, args.metric, args.out or os.path.join(args.dir, "batch_summary.png"))
    except InputError as e:
        print("plot_batch: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
