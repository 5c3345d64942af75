"""The paper's circle under Euler and RK4 (scripts/integrator_study.py, official bindings): RK4
at the 1 ms step is the step-converged flight, and Euler approaches it as its step shrinks.

Before issue 24 RK4 ran the next control tick at its last stage (t + h, a predicted state) and
stepped the ESCs and battery with that stage's values: its 1 ms circle sat 0.39 mm from the
converged one (1.576 against 1.184 mm RMS, t = 5-15 s). Now the tick is the step's start's
and RK4 at 1 ms and at 0.5 ms agree to 0.001 mm. Measured over 5-8 s here (the short window
keeps the test near 10 s): RK4 1.184 / 1.184 mm, Euler 1.524 (1 ms) / 1.329 (0.5 ms) mm.
"""
import importlib.util
import os

import mujoco

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("integrator_study",
                                              os.path.join(HERE, "..", "..", "scripts", "integrator_study.py"))
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)
study.dualhex.load_plugin()

EULER, RK4 = mujoco.mjtIntegrator.mjINT_EULER, mujoco.mjtIntegrator.mjINT_RK4


def test_rk4_is_step_converged_and_euler_approaches_it():
    rk4_1, _ = study.fly(RK4, 0.001, 8.0)
    rk4_half, _ = study.fly(RK4, 0.0005, 8.0)
    euler_1, _ = study.fly(EULER, 0.001, 8.0)
    euler_half, _ = study.fly(EULER, 0.0005, 8.0)
    print(f"[ measured ] RMS mm: RK4 {rk4_1 * 1e3:.4f} / {rk4_half * 1e3:.4f}, "
          f"Euler {euler_1 * 1e3:.4f} / {euler_half * 1e3:.4f} (1 ms / 0.5 ms)")
    # 0.02 mm: 20x the 0.001 mm measured, far below the 0.39 mm of the stage-4 tick.
    assert abs(rk4_1 - rk4_half) < 2e-5
    # Euler's first-order error halves with its step: it closes on RK4's.
    assert abs(euler_half - rk4_1) < abs(euler_1 - rk4_1)
    assert abs(euler_half - rk4_1) < 0.7 * abs(euler_1 - rk4_1)
