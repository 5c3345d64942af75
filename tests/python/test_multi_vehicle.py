"""Several vehicles in one model: models/dualhex.xml attached three times with MjSpec.

Each attach renames the plugin instance ("a/dualhex") and every element of the vehicle
("a/fuselage", "a/rotor1", its reference ghost "a/reference"); each instance finds its own
elements under that prefix (plugin/include/dualhex/plugin/instance_names.h). Official
`mujoco` bindings only; the plugin library is loaded by test_engine_plugin.py's module
(DUALHEX_PLUGIN_LIB, required), whose helpers these tests reuse.
Run:  DUALHEX_PLUGIN_LIB=build/plugin/libdualhex_plugin.so .venv/bin/python -m pytest -q tests/python/test_multi_vehicle.py
"""

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from test_engine_plugin import DT, LIB, MODELS, REPO, SCENE, fly

VEHICLE = os.path.join(MODELS, "dualhex.xml")
# Where each vehicle is attached (its frame in the world: it stands on the floor there) and
# where its reference ghost is moved, relative to where it starts (0.31 m above the frame).
PLACES = {"a/": [0.0, 0.0, 0.0], "b/": [1.5, 0.0, 0.0], "c/": [0.0, 1.5, 0.0]}
MOVES = {"a/": [0.0, 0.0, 0.6], "b/": [0.3, -0.3, 0.5], "c/": [-0.4, 0.2, 0.7]}  # 0.60, 0.66, 0.83 m
FLIGHT_S = 4.0


def world_spec(prefixes, edit=None):
    """A world with scene.xml's physics options and a floor, and dualhex.xml attached under
    each prefix at its place; `edit(prefix, child)` may change a vehicle's spec first."""
    scene = mujoco.MjSpec.from_file(SCENE)
    world = mujoco.MjSpec()
    world.option.timestep = scene.option.timestep  # the model's 1 ms
    world.option.integrator = scene.option.integrator
    world.option.gravity = scene.option.gravity
    world.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1])
    for prefix in prefixes:
        child = mujoco.MjSpec.from_file(VEHICLE)
        if edit:
            edit(prefix, child)
        world.attach(child, prefix=prefix, frame=world.worldbody.add_frame(pos=PLACES[prefix]))
    return world


def fly_to_targets(prefixes):
    """Compiles the world, moves each vehicle's own ghost by MOVES[prefix], flies FLIGHT_S s
    with the plugins' internal controllers; returns each vehicle's composite CoM and target."""
    m = world_spec(prefixes).compile()
    assert m.opt.timestep == DT
    d = mujoco.MjData(m)
    mocap = {p: m.body_mocapid[m.body(p + "reference").id] for p in prefixes}
    for p in prefixes:
        d.mocap_pos[mocap[p]] += MOVES[p]
    fly(m, d, FLIGHT_S)
    return {p: (d.subtree_com[m.body(p + "fuselage").id].copy(), d.mocap_pos[mocap[p]].copy()) for p in prefixes}


@pytest.fixture(scope="module")
def three():
    return fly_to_targets(list(PLACES))


def test_model_has_three_instances():
    m = world_spec(list(PLACES)).compile()
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_PLUGIN, i) for i in range(m.nplugin)]
    assert names == ["a/dualhex", "b/dualhex", "c/dualhex"]
    assert m.nmocap == 3
    for i, p in enumerate(PLACES):
        # Every rotor actuator and plugin sensor belongs to its own vehicle's instance.
        assert [m.actuator_plugin[m.actuator(f"{p}rotor{k}").id] for k in range(1, 7)] == [i] * 6
        assert m.sensor_plugin[m.sensor(p + "uwb_position").id] == i
        assert m.sensor(p + "estimate_attitude").dim[0] == 4  # the size is found under the prefix
        # The ghost comes with the vehicle, at its start: 0.31 m above the attach frame.
        assert np.allclose(m.body(p + "reference").pos, np.add(PLACES[p], [0, 0, 0.31]), atol=1e-12)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    for p in PLACES:  # ideal sensing: each UWB sensor reads its own vehicle's IMU site
        assert np.array_equal(d.sensor(p + "uwb_position").data, d.site(p + "imu_fuselage").xpos)


def test_three_vehicles_reach_their_own_targets(three):
    for p, (com, target) in three.items():
        err = float(np.linalg.norm(com - target))
        print(f"\n{p}: |CoM - target| after {FLIGHT_S} s = {err * 1e3:.4f} mm "
              f"(moved {np.linalg.norm(MOVES[p]):.2f} m)")
        # 5 mm after 4 s from standing still on the floor (0.64, 1.36, 1.70 mm measured on
        # MuJoCo 4.0.1): each controller follows its own ghost, not the others'.
        assert err < 5e-3, p


def test_attached_vehicle_flies_as_alone(three):
    alone = fly_to_targets(["a/"])
    diff = float(np.max(np.abs(alone["a/"][0] - three["a/"][0])))
    print(f"\na/ alone vs with b/ and c/: max |CoM difference| = {diff:.3e} m")
    # 1e-9 m: the vehicles share nothing but the floor (3e-14 m measured: the contact solver
    # sees all the feet at once during the take-off).
    assert diff < 1e-9


def test_missing_rotor_names_the_prefixed_actuator():
    def drop_rotor3(prefix, child):
        if prefix == "b/":
            child.delete(child.actuator("rotor3"))

    with pytest.raises(ValueError) as info:
        world_spec(list(PLACES), drop_rotor3).compile()
    msg = str(info.value)
    print(f"\nb/ without rotor3: {msg!r}")
    assert "plugin 'dualhex.vehicle', instance 'b/dualhex': actuator 'b/rotor3' not found" in msg


def test_example_three_vehicles():
    r = subprocess.run([sys.executable, os.path.join(REPO, "examples", "three_vehicles.py")], capture_output=True,
                       text=True, timeout=300, env={**os.environ, "DUALHEX_PLUGIN_LIB": LIB})
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stdout.splitlines() if "final error" in line]
    assert len(lines) == 3, r.stdout
    for line in lines:
        assert float(line.split("final error")[1].split()[0]) < 5.0, line  # mm
