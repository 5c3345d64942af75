"""dualhex.feedforward(model, data, vehicle=None): the reference feedforward as views into
data.plugin_state (python/dualhex/_feedforward.py, plugin/README.md "Modes and the reference").

1. The views are where the plugin library says its feedforward is (plugin_stateadr + the C ABI's
   offset), writable, zero after a reset, and nothing but the user writes them.
2. A velocity feedforward written through the view moves the vehicle that way, from the hover
   key (models/scene.xml); without it the vehicle stays put.
3. Naming the instance: None for the only one; an unknown name, or None with several
   (MjSpec.attach), raises naming the instances.
"""

import os

import mujoco
import numpy as np
import pytest

import dualhex

dualhex.load_plugin()
SCENE = os.path.join(dualhex.models_dir(), "scene.xml")
VEHICLE = os.path.join(dualhex.models_dir(), "dualhex.xml")


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_path(SCENE)


def hover(model):
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, model.key("hover").id)
    return d


def test_views_are_the_plugins_feedforward(model):
    d = mujoco.MjData(model)
    ff = dualhex.feedforward(model, d)
    assert ff.name == "dualhex" and ff.array.shape == (4, 3)
    start = model.plugin_stateadr[ff.instance] + dualhex.plugin_state_offset("feedforward")
    for k, (part, c_name) in enumerate([("v_W", "feedforward.v_W"), ("a_W", "feedforward.a_W"),
                                        ("w_B", "feedforward.w_B"), ("dw_B", "feedforward.dw_B_rad_s2")]):
        view = getattr(ff, part)
        assert view.shape == (3,) and view.flags.writeable
        assert np.shares_memory(view, d.plugin_state)
        adr = model.plugin_stateadr[ff.instance] + dualhex.plugin_state_offset(c_name)
        assert adr == start + 3 * k
        setattr(ff, part, (k + 1.0, k + 2.0, k + 3.0))  # assignment writes into the state
        np.testing.assert_array_equal(d.plugin_state[adr:adr + 3], (k + 1.0, k + 2.0, k + 3.0))
    np.testing.assert_array_equal(ff.array.ravel(), d.plugin_state[start:start + 12])
    with pytest.raises(AttributeError, match="v_W, a_W, w_B, dw_B"):
        ff.velocity = (1, 0, 0)
    mujoco.mj_resetData(model, d)
    assert not ff.array.any()  # zero after a reset; the view still points into d


def test_velocity_feedforward_moves_the_vehicle_that_way(model):
    duration = 0.5  # s
    steps = round(duration / model.opt.timestep)
    fuselage = model.body("fuselage").id

    d0 = hover(model)
    ff0 = dualhex.feedforward(model, d0)
    mujoco.mj_step(model, d0, nstep=steps)
    assert not ff0.array.any()  # written by nobody: still zero
    x0, vx0 = d0.xpos[fuselage][0], d0.qvel[0]

    d1 = hover(model)
    ff1 = dualhex.feedforward(model, d1)
    ff1.v_W = (0.5, 0.0, 0.0)  # m/s along world x, reference kept still: the controller pushes +x
    mujoco.mj_step(model, d1, nstep=steps)
    np.testing.assert_array_equal(ff1.v_W, (0.5, 0.0, 0.0))
    x1, vx1 = d1.xpos[fuselage][0], d1.qvel[0]
    y1 = d1.xpos[fuselage][1]
    print(f"\nafter {duration} s: no feedforward x = {x0 * 1e3:.4f} mm, vx = {vx0 * 1e3:.4f} mm/s; "
          f"v_W = 0.5 m/s: x = {x1 * 1e3:.3f} mm, vx = {vx1 * 1e3:.3f} mm/s, y = {y1 * 1e3:.4f} mm")
    assert abs(x0) < 1e-4 and abs(vx0) < 1e-3
    assert x1 > 1e-3 and vx1 > 1e-2       # it went +x, by far more than the unforced drift
    assert abs(y1) < 0.1 * x1             # and not sideways


def test_naming_the_vehicle(model):
    d = mujoco.MjData(model)
    assert dualhex.vehicle_instances(model) == {"dualhex": 0}
    assert dualhex.feedforward(model, d, "dualhex").instance == 0
    with pytest.raises(ValueError, match="no dualhex.vehicle instance 'b/dualhex'; the model has 'dualhex'"):
        dualhex.feedforward(model, d, "b/dualhex")
    with pytest.raises(ValueError, match="is data made from this model"):
        dualhex.feedforward(model, mujoco.MjData(mujoco.MjModel.from_xml_string("<mujoco/>")))


def test_two_vehicles():
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001  # the world's step (attach keeps the parent's): the frame loops' 1 kHz
    for prefix, y in (("a/", -1.0), ("b/", 1.0)):
        frame = spec.worldbody.add_frame(pos=[0, y, 0])
        spec.attach(mujoco.MjSpec.from_file(VEHICLE), prefix=prefix, frame=frame)
    m = spec.compile()
    d = mujoco.MjData(m)
    assert list(dualhex.vehicle_instances(m)) == ["a/dualhex", "b/dualhex"]
    with pytest.raises(ValueError, match="2 dualhex.vehicle instances; name one: vehicle= one of 'a/dualhex', 'b/dualhex'"):
        dualhex.feedforward(m, d)
    a, b = dualhex.feedforward(m, d, "a/dualhex"), dualhex.feedforward(m, d, "b/dualhex")
    a.v_W = (1.0, 2.0, 3.0)
    assert not b.array.any()
    np.testing.assert_array_equal(
        d.plugin_state[m.plugin_stateadr[a.instance] + dualhex.plugin_state_offset("feedforward.v_W"):][:3], (1, 2, 3))


def test_controller_status_matches_the_plugin_sensor_and_flags_a_lost_vehicle(model):
    """dualhex.controller_status is the controller_status sensor's values; it reports lost
    control once the reference is out of reach (ghost moved 3 m away), not before."""
    data = hover(model)
    mujoco.mj_forward(model, data)
    status = dualhex.controller_status(model, data)
    assert list(status) == list(dualhex._feedforward.STATUS_FIELDS)
    assert np.array_equal(np.array(list(status.values())), data.sensor("controller_status").data)
    assert status["lost_control"] == 0.0 and status["saturated"] == 0.0
    ghost = model.body("reference").mocapid[0]
    data.mocap_pos[ghost] += (3.0, 0.0, 0.0)
    mujoco.mj_forward(model, data)
    assert dualhex.controller_status(model, data)["lost_control"] == 1.0


def test_without_a_reference_body_the_vehicle_holds_its_first_pose():
    """A model whose vehicle has no reference mocap body: it holds where it started (issue 24:
    it used to fly to the world origin)."""
    key = mujoco.MjModel.from_xml_path(SCENE).key("hover")
    spec = mujoco.MjSpec.from_file(SCENE)
    spec.delete(spec.body("reference"))
    spec.delete(spec.key("hover"))  # its mocap pose has no body left
    m = spec.compile()
    d = mujoco.MjData(m)
    d.qpos[:], d.act[:] = key.qpos, key.act  # the hover key's airborne state, rotors at hover speed
    d.qpos[0:2] = (0.7, -0.4)  # away from the origin
    start = d.qpos[0:3].copy()
    for _ in range(1000):
        mujoco.mj_step(m, d)
    drift = np.linalg.norm(d.qpos[0:3] - start)
    print(f"[ measured ] without a reference body: {drift * 1e3:.3f} mm from the start after 1 s")
    # Measured 0.055 mm; 0.2 mm is about 3.6x that. Flying to the world origin, as it did before,
    # is 0.8 m.
    assert drift < 0.2e-3
