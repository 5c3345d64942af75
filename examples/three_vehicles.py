"""Three dual-frame hexacopters in one model, each flown by its own plugin instance.

models/dualhex.xml is attached three times with MjSpec under the prefixes a/, b/ and c/: each
attach brings the vehicle, its plugin instance ("a/dualhex") and its reference ghost, the mocap
body "a/reference". In the default mode (internal) each instance's controller flies its
vehicle to its own ghost, so moving the ghosts is all it takes. Official bindings only.

Run:  DUALHEX_PLUGIN_LIB=build/plugin/libdualhex_plugin.so .venv/bin/python examples/three_vehicles.py
It prints each vehicle's final error (composite centre of mass to its target) after 4 s.
"""

import os

import mujoco
import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
LIB = os.environ.get("DUALHEX_PLUGIN_LIB", os.path.join(REPO, "build", "plugin", "libdualhex_plugin.so"))
mujoco.mj_loadPluginLibrary(LIB)  # registers dualhex.vehicle before any model names it

# Where each vehicle stands (its attach frame) and how far its ghost is moved (m).
VEHICLES = {"a/": ([0.0, 0.0, 0.0], [0.0, 0.0, 0.6]),
            "b/": ([1.5, 0.0, 0.0], [0.3, -0.3, 0.5]),
            "c/": ([0.0, 1.5, 0.0], [-0.4, 0.2, 0.7])}

# The world: scene.xml's physics (1 ms Euler step) and a floor.
world = mujoco.MjSpec()
world.option.timestep = 0.001
world.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
world.option.gravity = [0.0, 0.0, -9.8]
world.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1])
for prefix, (place, _) in VEHICLES.items():
    vehicle = mujoco.MjSpec.from_file(os.path.join(REPO, "models", "dualhex.xml"))
    world.attach(vehicle, prefix=prefix, frame=world.worldbody.add_frame(pos=place))
m = world.compile()
d = mujoco.MjData(m)

# Each ghost (mocap body PREFIX/reference) starts on its vehicle: move it to the target.
mocap = {p: m.body_mocapid[m.body(p + "reference").id] for p in VEHICLES}
for prefix, (_, move) in VEHICLES.items():
    d.mocap_pos[mocap[prefix]] += move

for _ in range(int(round(4.0 / m.opt.timestep))):
    mujoco.mj_step(m, d)  # the three plugin instances run inside mj_step

for prefix in VEHICLES:
    com = d.subtree_com[m.body(prefix + "fuselage").id]  # the vehicle's composite centre of mass
    err = np.linalg.norm(com - d.mocap_pos[mocap[prefix]])
    print(f"{prefix}dualhex: final error {err * 1e3:.3f} mm")
