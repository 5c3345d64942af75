#!/usr/bin/env python3
"""Plot one dualhex flight: reads OUTDIR/trace.csv (and OUTDIR/summary.json if
present) and writes trajectory.png, position.png, attitude.png, frames.png and
rotors.png.

Usage:
    .venv/bin/python scripts/plot_run.py OUTDIR [--out DIR]

Run it with the project environment: .venv/bin/python (scripts/setup.sh installs matplotlib and numpy there).
Exit status: 0 on success, 2 on a missing or malformed input file.
"""

import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plotting import plt, save  # noqa: E402
import numpy as np  # noqa: E402

FRAME_TILT_LIMIT_DEG = 20.0
N_ROTORS = 6

POSITION = ["x", "y", "z"]
REF_POSITION = ["ref_x", "ref_y", "ref_z"]
ATTITUDE = ["roll_deg", "pitch_deg", "yaw_deg"]
REF_ATTITUDE = ["ref_roll_deg", "ref_pitch_deg", "ref_yaw_deg"]
FRAMES = [
    ("top_roll_deg", "top_roll_ref_deg", "top frame roll"),
    ("top_pitch_deg", "top_pitch_ref_deg", "top frame pitch"),
    ("bottom_roll_deg", "bottom_roll_ref_deg", "bottom frame roll"),
    ("bottom_pitch_deg", "bottom_pitch_ref_deg", "bottom frame pitch"),
]
OMEGAS = ["omega_%d" % i for i in range(1, N_ROTORS + 1)]
THRUSTS = ["thrust_%d" % i for i in range(1, N_ROTORS + 1)]

REQUIRED = (
    ["t"]
    + POSITION
    + REF_POSITION
    + ATTITUDE
    + REF_ATTITUDE
    + [c for f in FRAMES for c in f[:2]]
    + OMEGAS
    + THRUSTS
)

FLOWN_STYLE = dict(color="C0", lw=1.4, label="flown")
REF_STYLE = dict(color="k", lw=1.0, ls="--", alpha=0.8, label="reference")


class InputError(Exception):
    """A problem with the input files; reported as a message and exit 2."""


def read_trace(path):
    """Read trace.csv into a dict column name -> float numpy array."""
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError("%s: file is empty (no header line)" % path)
        header = [h.strip() for h in header]
        rows = []
        for row in reader:
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) < len(header):
                # A truncated last line (trace still being written): stop there.
                break
            rows.append(row[: len(header)])
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise InputError(
            "%s: missing column%s %s"
            % (path, "s" if len(missing) > 1 else "", ", ".join(repr(c) for c in missing))
        )
    if not rows:
        raise InputError("%s: no data rows" % path)
    index = {name: i for i, name in enumerate(header)}
    data = {}
    for name in REQUIRED:
        i = index[name]
        try:
            data[name] = np.array([float(r[i]) for r in rows])
        except ValueError as e:
            raise InputError("%s: column %r: not a number (%s)" % (path, name, e))
    return data


def read_summary(path):
    """summary.json as a dict, or {} when absent or unreadable."""
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            s = json.load(f)
        return s if isinstance(s, dict) else {}
    except (OSError, ValueError) as e:
        print("plot_run: warning: ignoring %s: %s" % (path, e), file=sys.stderr)
        return {}


def _find(d, keys):
    """First value found under any of keys, searching nested dicts too."""
    for k in keys:
        if k in d:
            return d[k]
    for v in d.values():
        if isinstance(v, dict):
            r = _find(v, keys)
            if r is not None:
                return r
    return None


def title_for(outdir, summary, data):
    name = _find(summary, ["scenario", "scenario_name", "name"])
    if isinstance(name, dict):
        name = name.get("name")
    if not name:
        name = os.path.basename(os.path.normpath(outdir)) or outdir
    parts = [str(name)]
    passed = _find(summary, ["pass", "passed", "ok", "success"])
    if isinstance(passed, bool):
        parts.append("PASS" if passed else "FAIL")
    rms = _find(summary, ["position_rms_m", "pos_rms_m", "position_rms", "pos_rms", "rms_position"])
    if isinstance(rms, (int, float)) and not isinstance(rms, bool):
        parts.append("position RMS %.1f mm" % (rms * 1000.0))
    else:
        err = position_error(data)
        parts.append("position RMS %.1f mm (from trace)" % (1000.0 * math.sqrt(np.mean(err**2))))
    return "  |  ".join(parts)


def position_error(data):
    return np.sqrt(sum((data[a] - data[r]) ** 2 for a, r in zip(POSITION, REF_POSITION)))


def _equal_xy(ax):
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)


def plot_trajectory(data, title, path):
    fig = plt.figure(figsize=(12, 5.5))
    fig.suptitle(title)
    ax = fig.add_subplot(1, 2, 1)
    ax.plot(data["ref_x"], data["ref_y"], **REF_STYLE)
    ax.plot(data["x"], data["y"], **FLOWN_STYLE)
    ax.plot(data["x"][0], data["y"][0], "o", color="C2", label="start")
    ax.plot(data["x"][-1], data["y"][-1], "s", color="C3", label="end")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("top view")
    _equal_xy(ax)
    ax.legend(loc="best", fontsize="small")

    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    ax3.plot(data["ref_x"], data["ref_y"], data["ref_z"], **REF_STYLE)
    ax3.plot(data["x"], data["y"], data["z"], **FLOWN_STYLE)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_title("3D view")
    # Same scale on all three axes so the path is not distorted.
    pts = np.concatenate(
        [np.stack([data[c] for c in POSITION]), np.stack([data[c] for c in REF_POSITION])], axis=1
    )
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    mid, half = (lo + hi) / 2.0, max(float((hi - lo).max()) / 2.0, 0.05)
    ax3.set_xlim(mid[0] - half, mid[0] + half)
    ax3.set_ylim(mid[1] - half, mid[1] + half)
    ax3.set_zlim(mid[2] - half, mid[2] + half)
    fig.tight_layout()
    save(fig, path)


def plot_position(data, title, path):
    t = data["t"]
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    fig.suptitle(title)
    for ax, a, r in zip(axes, POSITION, REF_POSITION):
        ax.plot(t, data[r], **REF_STYLE)
        ax.plot(t, data[a], **FLOWN_STYLE)
        ax.set_ylabel("%s [m]" % a)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    err_mm = 1000.0 * position_error(data)
    ax = axes[3]
    ax.plot(t, err_mm, color="C3", lw=1.2)
    positive = err_mm[err_mm > 0]
    if positive.size and positive.max() / max(positive.min(), 1e-9) > 100.0:
        ax.set_yscale("log")
    ax.set_ylabel("|error| [mm]")
    ax.set_xlabel("t [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(
        "position error: RMS %.1f mm, max %.1f mm" % (math.sqrt(np.mean(err_mm**2)), err_mm.max()),
        fontsize="medium",
    )
    fig.tight_layout()
    save(fig, path)


def plot_attitude(data, title, path):
    t = data["t"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    fig.suptitle(title)
    for ax, a, r in zip(axes, ATTITUDE, REF_ATTITUDE):
        ax.plot(t, data[r], **REF_STYLE)
        ax.plot(t, data[a], **FLOWN_STYLE)
        ax.set_ylabel("%s [deg]" % a.replace("_deg", ""))
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, path)


def plot_frames(data, title, path):
    t = data["t"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    fig.suptitle(title)
    lim = FRAME_TILT_LIMIT_DEG
    for ax, (a, r, label) in zip(axes.flat, FRAMES):
        ax.plot(t, data[r], **REF_STYLE)
        ax.plot(t, data[a], **FLOWN_STYLE)
        for s in (-1, 1):
            ax.axhline(s * lim, color="C3", lw=1.0, ls=":", label="limit ±%g°" % lim if s > 0 else None)
        peak = max(np.abs(data[a]).max(), np.abs(data[r]).max())
        span = max(lim * 1.15, peak * 1.1)
        ax.set_ylim(-span, span)
        ax.set_title("%s (max |flown| %.1f°)" % (label, np.abs(data[a]).max()), fontsize="medium")
        ax.set_ylabel("[deg]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize="small")
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, path)


def plot_rotors(data, title, path):
    t = data["t"]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    fig.suptitle(title)
    colors = ["C%d" % i for i in range(N_ROTORS)]
    for i, (c, col) in enumerate(zip(THRUSTS, colors), start=1):
        axes[0].plot(t, data[c], color=col, lw=1.0, label="rotor %d" % i)
    axes[0].set_ylabel("thrust [N]")
    axes[0].grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small", ncol=3)
    for i, (c, col) in enumerate(zip(OMEGAS, colors), start=1):
        axes[1].plot(t, data[c], color=col, lw=1.0, label="rotor %d" % i)
    axes[1].set_ylabel("omega [rad/s]")
    axes[1].set_xlabel("t [s]")
    axes[1].grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, path)


def main(argv=None):
    p = argparse.ArgumentParser(
        description="Plot a dualhex flight from OUTDIR/trace.csv (and summary.json)."
    )
    p.add_argument("outdir", metavar="OUTDIR", help="directory holding trace.csv and summary.json")
    p.add_argument("--out", metavar="DIR", help="where to write the PNGs (default: OUTDIR)")
    args = p.parse_args(argv)

    try:
        data = read_trace(os.path.join(args.outdir, "trace.csv"))
    except InputError as e:
        print("plot_run: error: %s" % e, file=sys.stderr)
        return 2
    summary = read_summary(os.path.join(args.outdir, "summary.json"))
    title = title_for(args.outdir, summary, data)

    out = args.out or args.outdir
    os.makedirs(out, exist_ok=True)
    plot_trajectory(data, title, os.path.join(out, "trajectory.png"))
    plot_position(data, title, os.path.join(out, "position.png"))
    plot_attitude(data, title, os.path.join(out, "attitude.png"))
    plot_frames(data, title, os.path.join(out, "frames.png"))
    plot_rotors(data, title, os.path.join(out, "rotors.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
