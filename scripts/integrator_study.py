#!/usr/bin/env python3
"""The paper's circle (radius 1 m, period 10 s, at 1.5 m) flown with MuJoCo's official bindings
under Euler and RK4 at several timesteps: how far each integrator's flight is from the
step-converged one. A user flying the vehicle from their own loop writes the reference ghost and
the feedforward before each step, as this does.

    .venv/bin/python scripts/integrator_study.py [--timesteps 0.001 0.00025] [--duration 15]

Prints, per integrator and timestep, the composite centre of mass's RMS and largest distance from
the reference over t = 5 s to the end (the start transient left out)."""
import argparse
import math
import os
import sys

import mujoco
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import dualhex  # noqa: E402

OMEGA = 2 * math.pi / 10.0  # rad/s, one lap in 10 s


def reference(t):
    """Position, velocity and acceleration of the circle at t (centre (2.3, 3.5, 1.5))."""
    c, s = math.cos(OMEGA * t), math.sin(OMEGA * t)
    return (np.array([2.3 - c, 3.5 - s, 1.5]), np.array([OMEGA * s, -OMEGA * c, 0.0]),
            np.array([OMEGA ** 2 * c, OMEGA ** 2 * s, 0.0]))


def fly(integrator, timestep_s, duration_s):
    spec = mujoco.MjSpec.from_file(os.path.join(dualhex.models_dir(), "scene.xml"))
    spec.option.integrator = integrator
    spec.option.timestep = timestep_s  # before compile: the plugin sizes its delay lines from it
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("hover").id)  # airborne, rotors at hover speed
    ghost = m.body("reference").mocapid[0]
    fuselage = m.body("fuselage").id
    ff = dualhex.feedforward(m, d)
    d.qpos[0:3] = reference(0.0)[0]
    errors = []
    for _ in range(int(round(duration_s / timestep_s))):
        p, v, a = reference(d.time)
        d.mocap_pos[ghost] = p
        ff.v_W, ff.a_W = v, a
        mujoco.mj_step(m, d)
        if d.time > 5.0:
            errors.append(np.linalg.norm(d.subtree_com[fuselage] - reference(d.time)[0]))
    e = np.array(errors)
    return math.sqrt(float((e * e).mean())), float(e.max())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timesteps", type=float, nargs="+", default=[0.001, 0.0005, 0.00025])
    ap.add_argument("--duration", type=float, default=15.0, help="s (default 15)")
    args = ap.parse_args()
    if args.duration <= 5.0:
        ap.error("--duration must exceed the 5 s start that is left out")
    dualhex.load_plugin()
    for name, integrator in (("Euler", mujoco.mjtIntegrator.mjINT_EULER), ("RK4", mujoco.mjtIntegrator.mjINT_RK4)):
        for dt in args.timesteps:
            rms, worst = fly(integrator, dt, args.duration)
            print(f"{name:5s} timestep {dt * 1e3:.3f} ms: position RMS {rms * 1e3:.3f} mm, max {worst * 1e3:.3f} mm")


if __name__ == "__main__":
    main()
