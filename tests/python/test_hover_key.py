"""The keyframe "hover" of models/scene.xml, with the official `mujoco` bindings only.

mj_resetDataKeyframe(m, d, "hover") puts the vehicle at 1 m, level, at rest, its rotors at hover
speed and the reference ghost at the same point; the internal controller then holds it: over 2 s
of mj_step the fuselage stays within 2 mm of the key's position.
Run:  DUALHEX_PLUGIN_LIB=build/plugin/libdualhex_plugin.so .venv/bin/python -m pytest -q tests/python/test_hover_key.py
"""

import math
import os

import mujoco
import numpy as np
import pytest

LIB = os.environ.get("DUALHEX_PLUGIN_LIB", "")
if not LIB or not os.path.isfile(LIB):
    pytest.fail(f"DUALHEX_PLUGIN_LIB={LIB!r}: point it at libdualhex_plugin.so", pytrace=False)
mujoco.mj_loadPluginLibrary(os.path.abspath(LIB))

SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "models", "scene.xml")
# The key's promise is 2 mm over 2 s (issue 24); measured 0.056 mm since the first step primes
# the ESCs from act (2.74 mm before, when they started from a zero integrator): the limit is
# about 2.7x the measured, so a start transient coming back fails it.
HOLD_M = 0.15e-3
DURATION_S = 2.0


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_path(SCENE)


def test_key_is_an_airborne_level_hover_at_rest(model):
    key = model.key("hover")
    fuselage = model.body("fuselage").id
    adr = model.jnt_qposadr[model.body_jntadr[fuselage]]
    np.testing.assert_array_equal(key.qpos[adr:adr + 7], [0, 0, 1, 1, 0, 0, 0])
    assert not key.qvel.any()
    assert not np.delete(key.qpos, range(adr, adr + 7)).any()  # the frame hinges at 0
    np.testing.assert_array_equal(key.mpos.reshape(-1, 3)[model.body_mocapid[model.body("reference").id]], [0, 0, 1])
    # Rotor speeds: each rotor lifts a sixth of the weight, from the model's own numbers.
    mass = mujoco.mj_getTotalmass(model)
    g = -model.opt.gravity[2]
    config = mujoco.MjSpec.from_file(SCENE).plugins[0].config  # the instance's config keys
    c_l, omega_max = float(config["thrust_coefficient"]), float(config["omega_max"])
    hover = math.sqrt(mass * g / (6 * c_l))
    print(f"\nm = {mass} kg, g = {g} m/s^2, C_L = {c_l}: hover speed {hover!r} rad/s, u = {hover / omega_max!r}")
    for a in range(model.nu):
        assert key.act[model.actuator_actadr[a]] == pytest.approx(hover, rel=1e-12)
        assert key.ctrl[a] == pytest.approx(hover / omega_max, rel=1e-12)


def test_hover_key_holds_within_2_mm(model):
    d = mujoco.MjData(model)
    key = model.key("hover").id
    mujoco.mj_resetDataKeyframe(model, d, key)
    mujoco.mj_forward(model, d)
    fuselage = model.body("fuselage").id
    start = model.key_qpos[key][model.jnt_qposadr[model.body_jntadr[fuselage]]:][:3].copy()
    np.testing.assert_allclose(d.xpos[fuselage], start, atol=1e-12)
    worst, worst_t = 0.0, 0.0
    for _ in range(round(DURATION_S / model.opt.timestep)):
        mujoco.mj_step(model, d)
        err = float(np.linalg.norm(d.xpos[fuselage] - start))  # xpos of the step's start state
        if err > worst:
            worst, worst_t = err, d.time
    mujoco.mj_forward(model, d)
    final = float(np.linalg.norm(d.xpos[fuselage] - start))
    worst = max(worst, final)
    warned = [mujoco.mjtWarning(i).name for i in range(len(d.warning)) if d.warning[i].number > 0]
    print(f"\nhover key, {DURATION_S} s: max |fuselage - key| = {worst * 1e3:.4f} mm at t = {worst_t:.3f} s, "
          f"final {final * 1e3:.4f} mm (limit {HOLD_M * 1e3} mm)")
    assert not warned, warned
    assert worst < HOLD_M
