"""The dualhex.vehicle engine plugin as a Python user sees it.

Uses nothing of the project but the plugin library (DUALHEX_PLUGIN_LIB, required) and the
model files under models/; everything else is the official `mujoco` bindings and numpy.
Run:  DUALHEX_PLUGIN_LIB=build-py/plugin/libdualhex_plugin.so .venv/bin/python -m pytest -q tests/python
"""

import ctypes
import os
import shutil
import subprocess
import sys
import textwrap

import mujoco
import mujoco.rollout
import numpy as np
import pytest

# --- the library: required, loaded once per process (a loaded library cannot be unloaded) ---
LIB = os.environ.get("DUALHEX_PLUGIN_LIB", "")
if not LIB:
    pytest.fail("DUALHEX_PLUGIN_LIB is not set: point it at libdualhex_plugin.so "
                "(e.g. build-py/plugin/libdualhex_plugin.so)", pytrace=False)
if not os.path.isfile(LIB):
    pytest.fail(f"DUALHEX_PLUGIN_LIB={LIB!r} does not exist (build the dualhex_plugin target)", pytrace=False)
LIB = os.path.abspath(LIB)

CALLBACKS = ("mjcb_passive", "mjcb_control", "mjcb_act_dyn", "mjcb_act_gain", "mjcb_act_bias",
             "mjcb_sensor", "mjcb_time", "mjcb_contactfilter")
LIBMUJOCO = os.path.join(os.path.dirname(mujoco.__file__), f"libmujoco.so.{mujoco.__version__}")


def callback_values():
    """The libmujoco globals mjcb_* of the copy the bindings use (RTLD_NOLOAD: never a second one)."""
    try:
        lib = ctypes.CDLL(LIBMUJOCO, mode=os.RTLD_NOLOAD | os.RTLD_GLOBAL)
    except OSError:
        lib = ctypes.CDLL(LIBMUJOCO, mode=os.RTLD_GLOBAL)
    return {name: ctypes.c_void_p.in_dll(lib, name).value for name in CALLBACKS}


CALLBACKS_BEFORE_LOAD = callback_values()
mujoco.mj_loadPluginLibrary(LIB)

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODELS = os.path.join(REPO, "models")
SCENE = os.path.join(MODELS, "scene.xml")

# Physical constants the model declares (models/dualhex.xml, scene.xml).
C_L = 5.221570012628015e-7  # N s^2, config key thrust_coefficient (physics/propulsion_data.h)
OMEGA_MAX = 2231.4446622439714  # rad/s, config key omega_max: w_cmd = u * OMEGA_MAX
KAPPA = 0.014275714276855098    # m, |gear[5]|: drag torque = KAPPA * thrust
KT = 60.0 / (2 * np.pi * 2400.0)  # N m/A, 1 / Kv (config key motor_kv)
LOSS = KT * 1.0 / (2 * np.pi * 2400.0 / 60.0 * (10.0 - 0.042 * 1.0))  # N m per rad/s: K_t I_0 / w_0
# Where the plugin keeps what these tests write, asked of the library by name
# (plugin/plugin_state_offsets.h): a hard-coded offset would write into the wrong field the
# day a struct before it grows.
_OFFSETS = ctypes.CDLL(LIB)
_OFFSETS.dualhex_plugin_state_offset.restype = ctypes.c_int
_OFFSETS.dualhex_plugin_state_offset.argtypes = [ctypes.c_char_p]
_OFFSETS.dualhex_plugin_state_names.restype = ctypes.c_char_p


def state_offset(name):
    off = _OFFSETS.dualhex_plugin_state_offset(name.encode())
    assert off >= 0, f"the plugin does not know plugin_state part {name!r}"
    return off


FEEDFORWARD = state_offset("feedforward.v_W")        # v_W, a_W, body rate w_B, its derivative
ESC_INTEGRAL = state_offset("propulsion.esc_integral_A")  # the ESC speed loops' integrators (A)
G = 9.8                     # m/s^2, scene gravity
DT = 0.001                  # s, scene timestep
HOVER = np.array([0.0, 0.0, 1.0])  # m, hover point of the composite centre of mass
Z_GROUND = 0.31             # m, the composite CoM standing on the floor

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS
MOCAP = mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT


def steps(seconds):
    return int(round(seconds / DT))


def load_scene(path=SCENE):
    return mujoco.MjModel.from_xml_path(path)


def vehicle_bodies(m):
    """Body ids of the vehicle: the fuselage and everything under it."""
    fus = m.body("fuselage").id
    return [b for b in range(m.nbody) if m.body_rootid[b] == fus]


def composite_com(m, d):
    """Composite centre of mass of the vehicle, from subtree_com of "fuselage" (the subtree is
    the whole vehicle; subtree_com is MuJoCo's mass-weighted mean), cross-checked against the
    explicit mass-weighted mean of the bodies' xipos."""
    fus = m.body("fuselage").id
    com = d.subtree_com[fus].copy()
    ids = vehicle_bodies(m)
    mass = m.body_mass[ids]
    explicit = (mass[:, None] * d.xipos[ids]).sum(axis=0) / mass.sum()
    # 1e-12 m: the same sum in a different order; only rounding can differ.
    assert np.max(np.abs(com - explicit)) < 1e-12
    return com


def thrusts(m, d):
    return np.array([d.actuator_force[m.actuator(f"rotor{i}").id] for i in range(1, 7)])


def fly(m, d, seconds):
    for _ in range(steps(seconds)):
        mujoco.mj_step(m, d)


def internal_hover():
    """Takes off from the floor to HOVER, settles 8 s, then holds 5 s; returns the hold's
    max CoM error and thrust sums."""
    m = load_scene()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    com0 = composite_com(m, d)
    # 1e-9 m: the model places the composite CoM at the fuselage origin, 0.31 m up.
    assert np.max(np.abs(com0 - [0.0, 0.0, Z_GROUND])) < 1e-9, com0
    d.mocap_pos[0] = HOVER
    fly(m, d, 8.0)
    max_err = 0.0
    sums = []
    for _ in range(steps(5.0)):
        mujoco.mj_step(m, d)
        max_err = max(max_err, float(np.linalg.norm(composite_com(m, d) - d.mocap_pos[0])))
        sums.append(thrusts(m, d).sum())
    return dict(m=m, d=d, max_err=max_err, thrust_sum=float(np.mean(sums)),
                thrust_sum_spread=float(np.ptp(sums)))


@pytest.fixture(scope="module")
def hover():
    return internal_hover()


# --- 1. hover ------------------------------------------------------------------------------
def test_hover_holds_reference(hover):
    print(f"\nhover: max |CoM - reference| over 5 s = {hover['max_err'] * 1e3:.6f} mm, "
          f"mean thrust sum {hover['thrust_sum']:.9f} N (spread {hover['thrust_sum_spread']:.3e} N)")
    # 1 mm: the requirement for a settled hover with ideal sensing and no disturbance; the
    # controller's steady state error is far smaller, so 1 mm catches any regression of the
    # controller, the allocation or the plugin's force application.
    assert hover["max_err"] < 1e-3


# --- 2. step of the reference --------------------------------------------------------------
def test_sideways_step():
    m = load_scene()
    d = mujoco.MjData(m)
    d.mocap_pos[0] = HOVER
    fly(m, d, 8.0)
    d.mocap_pos[0] = HOVER + [0.0, 0.5, 0.0]
    fly(m, d, 3.0)
    err = float(np.linalg.norm(composite_com(m, d) - d.mocap_pos[0]))
    print(f"\nsideways 0.5 m step: |CoM - reference| 3 s later = {err * 1e3:.6f} mm")
    # 5 mm (1 % of the step) 3 s after an unshaped step with no feedforward: issue 12's
    # requirement, 2.6x the 1.92 mm measured on MuJoCo 4.0.1. The tail is set by the position
    # cascade's slowest closed-loop pole: position P kp over the velocity PI (kv, ki) gives
    # e''' + kv e'' + (kv kp + ki) e' + ki kp e = 0; with kp 3/s, kv 8/s it is a real root at
    # -0.95/s for ki 8/s^2 (5.50 mm here) and about -1.5/s for ki 16/s^2, the default since.
    assert err < 5e-3


# --- 3. external mode ----------------------------------------------------------------------
def external_models(tmp_path):
    """A copy of models/ with mode="external" and the air's effects off (rotors in free, still
    air: the known answers below); returns the scene path."""
    dst = tmp_path / "models"
    shutil.copytree(MODELS, dst)
    xml = (dst / "dualhex.xml").read_text()
    assert xml.count('value="internal"') == 1
    xml = xml.replace('value="internal"', 'value="external"')
    # The command latency off too: the test sets the rotors' speed and ESC state, not the
    # delay line of commands sent before it started.
    key = '<config key="command_latency" value="0.001"/>'
    assert xml.count(key) == 1, key
    xml = xml.replace(key, '<config key="command_latency" value="0"/>')
    for effect in ("interference", "rotor_drag", "inflow", "ground_effect", "airframe_drag"):
        key = f'<config key="aero.{effect}" value="true"/>'
        assert xml.count(key) == 1, key
        xml = xml.replace(key, key.replace("true", "false"))
    (dst / "dualhex.xml").write_text(xml)
    return str(dst / "scene.xml")


def test_state_offsets_by_name():
    """The named offsets cover the instance's whole plugin_state and agree with each other."""
    m = load_scene()
    names = dict(line.split() for line in _OFFSETS.dualhex_plugin_state_names().decode().splitlines())
    # The fixed parts end where the delay lines start; their rows close the instance's state.
    import ctypes
    rows = (ctypes.c_int(), ctypes.c_int())
    _OFFSETS.dualhex_delay_lines.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    assert _OFFSETS.dualhex_delay_lines(m._address, 0, ctypes.byref(rows[0]), ctypes.byref(rows[1])) == 0
    assert state_offset("delay_lines") + 6 * (rows[0].value + rows[1].value) == m.plugin_statenum[0]
    assert state_offset("feedforward.w_B") == FEEDFORWARD + 6
    assert _OFFSETS.dualhex_plugin_state_offset(b"no_such_part") == -1
    # A fresh mjData holds the documented defaults where the names say: scales 1, no integral.
    d = mujoco.MjData(m)
    base = m.plugin_stateadr[0]
    for part in ("rotor_run.thrust_scale", "rotor_run.motor_tau_scale", "rotor_run.inertia_scale"):
        np.testing.assert_array_equal(d.plugin_state[base + state_offset(part):][:6], np.ones(6))
    assert d.plugin_state[base + state_offset("propulsion.battery_soc")] == 1.0


def test_external_mode_hover_thrust(hover, tmp_path):
    m = load_scene(external_models(tmp_path))
    d = mujoco.MjData(m)
    mass = float(m.body_mass[vehicle_bodies(m)].sum())
    # The hover command on the DShot grid (2000 steps: the ESC quantises every command).
    u = np.round(np.sqrt(mass * G / 6.0 / C_L) / OMEGA_MAX * 1999.0) / 1999.0
    w = u * OMEGA_MAX
    d.qpos[2] = HOVER[2]  # airborne: the feet are 0.69 m above the floor
    d.act[:] = w          # rotors already at hover speed, their ESCs holding it: the current
    esc = m.plugin_stateadr[0] + ESC_INTEGRAL  # that balances drag and losses, (Q + loss) / K_t
    d.plugin_state[esc:esc + 6] = (KAPPA * C_L * w * w + LOSS * w) / KT
    d.ctrl[:] = u
    d.mocap_pos[0] = [5.0, 5.0, 3.0]  # the reference is ignored in external mode
    fly(m, d, 0.5)
    ext_sum = float(thrusts(m, d).sum())
    print(f"\nexternal: m = {mass} kg, u = {u:.12f}, w = {w:.9f} rad/s, thrust sum {ext_sum:.12f} N "
          f"(m g = {mass * G:.12f} N); internal hover {hover['thrust_sum']:.12f} N, "
          f"difference {ext_sum - hover['thrust_sum']:.3e} N")
    # 1e-7 rad/s and 1e-9 N: at act = w_cmd with the steady current the ESC loop's acceleration
    # is zero to rounding (the integrator's current is computed here, not by the plugin), so the
    # speeds and the thrust stay at their initial values.
    assert np.max(np.abs(d.act - w)) < 1e-7
    assert abs(ext_sum - 6 * C_L * w * w) < 1e-9
    # The controller is off: the vehicle did not climb towards the reference at z = 3 m;
    # (hover thrust, so it keeps its height to within the 0.5 s drift: 1 cm).
    assert abs(d.subtree_com[m.body("fuselage").id][2] - HOVER[2]) < 1e-2
    # 1e-3 relative (8 mN): in a settled internal hover the thrust sum is m g to within the
    # residual vertical acceleration and the frames' tilt cosine, both tiny at zero attitude;
    # the external command sits on the DShot grid, up to 0.5/1999 of w_max from the hover
    # speed: 7e-4 of the thrust. 1e-3 still flags a mismatch of mass, C_L or allocation.
    assert abs(ext_sum - hover["thrust_sum"]) < 1e-3 * mass * G


# --- 4. rollout ----------------------------------------------------------------------------
def test_rollout_matches_sequential():
    m = load_scene()
    nstate = mujoco.mj_stateSize(m, FULL)
    nbatch, nstep = 8, 1000
    initial = np.empty((nbatch, nstate))
    mocap = np.empty((nbatch, 1, mujoco.mj_stateSize(m, MOCAP)))
    for k in range(nbatch):
        d = mujoco.MjData(m)
        # Different references and flight times: different qpos/qvel/act/plugin_state.
        d.mocap_pos[0] = [0.1 * k, -0.05 * k, 0.6 + 0.1 * k]
        d.mocap_quat[0] = [np.cos(0.05 * k), 0.0, 0.0, np.sin(0.05 * k)]
        fly(m, d, 1.0 + 0.1 * k)
        d.qvel[:3] += [0.02 * k, -0.01 * k, 0.03]
        mujoco.mj_getState(m, d, initial[k], FULL)
        # The run's reference (user input, not in FULLPHYSICS): one more move.
        d.mocap_pos[0] += [0.2, 0.1, 0.1]
        mujoco.mj_getState(m, d, mocap[k, 0], MOCAP)
    assert len({initial[k, -mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_PLUGIN):].tobytes()
                for k in range(nbatch)}) == nbatch  # plugin_state differs between the 8

    threads = [mujoco.MjData(m) for _ in range(2)]
    states, sensors = mujoco.rollout.rollout(m, threads, initial, mocap, control_spec=MOCAP, nstep=nstep,
                                             initial_warmstart=np.zeros((nbatch, m.nv)))

    expect = np.empty_like(states)
    expect_sensors = np.empty_like(sensors)
    for k in range(nbatch):
        d = mujoco.MjData(m)  # zero ctrl, applied forces and warmstart, like the rollout
        mujoco.mj_setState(m, d, initial[k], FULL)
        mujoco.mj_setState(m, d, mocap[k, 0], MOCAP)
        for t in range(nstep):
            mujoco.mj_step(m, d)
            mujoco.mj_getState(m, d, expect[k, t], FULL)
            expect_sensors[k, t] = d.sensordata
    # Exact: one thread or two, each run is the same sequence of floating point operations
    # on state that lives wholly in mjData (no hidden per-thread or global state).
    assert np.array_equal(states, expect)
    assert np.array_equal(sensors, expect_sensors)
    # The runs did fly (not a trivially frozen state): they differ from their initial states.
    assert all(not np.array_equal(states[k, -1], initial[k]) for k in range(nbatch))


# --- 5. without the library ----------------------------------------------------------------
def test_unknown_plugin_without_library():
    code = textwrap.dedent(f"""
        import mujoco
        try:
            mujoco.MjModel.from_xml_path({SCENE!r})
        except ValueError as e:
            print(str(e))
            raise SystemExit(3)
        raise SystemExit(0)
    """)
    env = {k: v for k, v in os.environ.items() if k != "DUALHEX_PLUGIN_LIB"}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    print(f"\nwithout library: rc {r.returncode}, message {r.stdout.strip()!r}")
    assert r.returncode == 3, (r.returncode, r.stdout, r.stderr)
    assert "dualhex.vehicle" in r.stdout and "not found" in r.stdout, r.stdout


# --- 6. copies, states, resets, callbacks --------------------------------------------------
STATE_FIELDS = ("time", "qpos", "qvel", "act", "plugin_state", "actuator_force", "sensordata")


def assert_same(a, b):
    for f in STATE_FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f


def flying(seconds=2.0):
    m = load_scene()
    d = mujoco.MjData(m)
    d.mocap_pos[0] = HOVER
    fly(m, d, seconds)
    assert d.nefc == 0  # airborne, no joint limit active: no constraint (warmstart is moot)
    return m, d


def test_copy_data_continues_bit_for_bit():
    m, d = flying()
    d2 = mujoco.MjData(m)
    mujoco.mj_copyData(d2, m, d)
    for dd in (d, d2):
        dd.mocap_pos[0] = HOVER + [0.3, -0.2, 0.1]  # a manoeuvre after the copy
        fly(m, dd, 1.0)
    # Exact: everything that evolves is in mjData (act, plugin_state), copied by mj_copyData.
    assert_same(d, d2)


def test_get_set_state_continues_bit_for_bit():
    m, d = flying()
    state = np.empty(mujoco.mj_stateSize(m, FULL))
    mujoco.mj_getState(m, d, state, FULL)
    d2 = mujoco.MjData(m)
    mujoco.mj_setState(m, d2, state, FULL)
    d2.mocap_pos[:] = d.mocap_pos  # the reference is user input, not part of FULLPHYSICS
    d2.mocap_quat[:] = d.mocap_quat
    for dd in (d, d2):
        dd.mocap_pos[0] = HOVER + [0.3, -0.2, 0.1]
        fly(m, dd, 1.0)
    # Exact: FULLPHYSICS holds time, qpos, qvel, act, history and plugin_state: the whole flight.
    assert_same(d, d2)


def test_reset_data_equals_fresh_data():
    m, d = flying()
    mujoco.mj_resetData(m, d)
    fresh = mujoco.MjData(m)
    assert_same(d, fresh)  # exact: the reset callback restores the initial plugin_state
    for dd in (d, fresh):
        dd.mocap_pos[0] = HOVER
        fly(m, dd, 3.0)  # take-off from the floor (contacts) and climb
    assert_same(d, fresh)


def test_no_global_callbacks():
    """The plugin installs no mjcb_ callback. The official bindings themselves set mjcb_time
    when imported (a bare libmujoco has it NULL); so in this process the other seven must be
    NULL and mjcb_time unchanged by loading the library and flying, and in a bare-C subprocess
    (ctypes on libmujoco only, no bindings) all eight must be NULL after loading and stepping."""
    m, d = flying(0.5)
    fly(m, d, 0.5)
    after = callback_values()
    print(f"\nmjcb_ before loading the library {CALLBACKS_BEFORE_LOAD}, after flight {after}")
    assert after == CALLBACKS_BEFORE_LOAD, (CALLBACKS_BEFORE_LOAD, after)
    assert all(after[name] is None for name in CALLBACKS if name != "mjcb_time"), after
    for name in CALLBACKS:  # the bindings' own Python-level view agrees: nothing set
        assert getattr(mujoco, "get_" + name)() is None, name

    code = textwrap.dedent(f"""
        import ctypes, os
        mj = ctypes.CDLL({LIBMUJOCO!r}, mode=os.RTLD_GLOBAL)
        mj.mj_loadXML.restype = ctypes.c_void_p
        mj.mj_loadXML.argtypes = [ctypes.c_char_p, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
        mj.mj_makeData.restype = ctypes.c_void_p
        mj.mj_makeData.argtypes = [ctypes.c_void_p]
        mj.mj_step.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        mj.mj_deleteData.argtypes = [ctypes.c_void_p]
        mj.mj_deleteModel.argtypes = [ctypes.c_void_p]
        mj.mj_loadPluginLibrary.argtypes = [ctypes.c_char_p]
        names = {CALLBACKS!r}
        values = lambda: [ctypes.c_void_p.in_dll(mj, n).value for n in names]
        before = values()
        mj.mj_loadPluginLibrary({LIB!r}.encode())
        err = ctypes.create_string_buffer(1000)
        m = mj.mj_loadXML({SCENE!r}.encode(), None, err, 1000)
        assert m, err.value
        d = mj.mj_makeData(m)
        for _ in range(1000):
            mj.mj_step(m, d)
        print([before, values()])
        mj.mj_deleteData(d)
        mj.mj_deleteModel(m)
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    print(f"bare libmujoco: before load, after load + 1000 steps: {r.stdout.strip()}")
    assert r.stdout.strip() == str([[None] * 8, [None] * 8]), r.stdout


# --- 7. bad config -------------------------------------------------------------------------
@pytest.mark.parametrize("key,value,allowed", [
    ("tau_esc", "-1", "config key 'tau_esc' = -1 is out of range; allowed: [0, 1] s (0: open loop, duty = command)"),
    ("motor_kv", "fast", "config key 'motor_kv' = \"fast\" is not a number; allowed: (0, 100000] rpm/V"),
    ("mode", "manual", "config key 'mode' = \"manual\"; allowed: internal, external"),
])
def test_bad_config_value(tmp_path, capfd, key, value, allowed):
    dst = tmp_path / "models"
    shutil.copytree(MODELS, dst)
    xml = (dst / "dualhex.xml").read_text()
    start = xml.index(f'<config key="{key}" value="')
    end = xml.index("/>", start)
    xml = xml[:start] + f'<config key="{key}" value="{value}"' + xml[end:]
    (dst / "dualhex.xml").write_text(xml)
    with pytest.raises(ValueError) as info:
        load_scene(str(dst / "scene.xml"))
    msg = str(info.value)
    print(f"\nbad config {key}={value}: {msg!r}")
    # The reason exactly once in what the user sees: the exception and stderr (it was twice in
    # the exception, after "plugin->init failed for plugin id 0").
    seen = msg + capfd.readouterr().err
    assert seen.count(f"plugin 'dualhex.vehicle', instance 'dualhex': {allowed}") == 1, seen
    assert seen.count(f"config key '{key}'") == 1, seen


def test_plugin_sensors_readable_by_name():
    """The vehicle's sensors are plugin sensors: d.sensor(name).data in any MuJoCo program."""
    m = load_scene()
    d = mujoco.MjData(m)
    d.mocap_pos[0] = HOVER
    fly(m, d, 2.0)
    mujoco.mj_forward(m, d)
    # Ideal sensing (the shipped default): the BMI088 output is MuJoCo's own gyro of the same
    # site, and the estimate is the truth the controller flies on (1e-12: same functions).
    np.testing.assert_allclose(d.sensor("bmi088_gyro").data, d.sensor("fuselage_gyro").data, rtol=0, atol=1e-12)
    np.testing.assert_allclose(d.sensor("bmi088_accel").data, d.sensor("fuselage_accel").data, rtol=0, atol=1e-12)
    np.testing.assert_allclose(d.sensor("estimate_position").data, composite_com(m, d), rtol=0, atol=1e-12)
    assert d.sensor("estimate_attitude").data.shape == (4,)
    assert d.sensor("estimate_tilts").data.shape == (4,)


def ramp_lag(feedforward):
    """The mocap reference moves along x at 0.3 m/s for 4 s; returns |CoM - reference| at the
    end, with or without the velocity feedforward written into plugin_state."""
    m = load_scene()
    d = mujoco.MjData(m)
    d.mocap_pos[0] = HOVER
    fly(m, d, 6.0)
    ff = m.plugin_stateadr[0] + FEEDFORWARD  # PluginStateLayout::kFeedforward: v_W, a_W, body rate, its derivative
    speed = 0.3
    for _ in range(steps(4.0)):
        d.mocap_pos[0] += [speed * DT, 0.0, 0.0]
        if feedforward:
            d.plugin_state[ff:ff + 3] = [speed, 0.0, 0.0]
        mujoco.mj_step(m, d)
    return float(np.linalg.norm(composite_com(m, d) - d.mocap_pos[0]))


def test_reference_feedforward_array():
    """The feedforward array is read: with the ramp's velocity fed forward the vehicle keeps up
    with the moving ghost; without it, it lags (the position loop's P gain, 3/s, plus the
    velocity PI's integral, leaves a lag of order v / 3 s^-1 = 0.1 m at first)."""
    with_ff, without_ff = ramp_lag(True), ramp_lag(False)
    print(f"\nramp 0.3 m/s, 4 s: lag {with_ff * 1e3:.3f} mm with feedforward, {without_ff * 1e3:.3f} mm without")
    # Measured on MuJoCo 4.0.1: 0.316 mm with, 99.5 mm without. Bounds at about 3x and 1/2 of
    # those: a lost feedforward, or one read from the wrong place, fails.
    assert with_ff < 1e-3
    assert without_ff > 0.05


def yaw_ramp_lag(feedforward):
    """The mocap reference turns about z at 0.5 rad/s for 2 s; returns the fuselage's yaw lag
    (rad) at the end, with or without the body-rate feedforward in plugin_state."""
    m = load_scene()
    d = mujoco.MjData(m)
    d.mocap_pos[0] = HOVER
    fly(m, d, 6.0)
    ff = m.plugin_stateadr[0] + FEEDFORWARD + 6  # PluginStateLayout::kFeedforward + 6: w_B
    rate, yaw = 0.5, 0.0
    for _ in range(steps(2.0)):
        yaw += rate * DT
        d.mocap_quat[0] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        if feedforward:
            d.plugin_state[ff:ff + 3] = [0.0, 0.0, rate]
        mujoco.mj_step(m, d)
    q = d.xquat[m.body("fuselage").id]
    actual = 2.0 * np.arctan2(q[3], q[0])
    return abs((yaw - actual + np.pi) % (2 * np.pi) - np.pi)


def test_reference_body_rate_feedforward():
    """The body-rate slots of the feedforward array are read (converted to Euler rates for the
    controller): a yaw ramp is tracked with a smaller lag with them than without."""
    with_ff, without_ff = yaw_ramp_lag(True), yaw_ramp_lag(False)
    print(f"\nyaw ramp 0.5 rad/s, 2 s: lag {np.degrees(with_ff):.4f} deg with feedforward, "
          f"{np.degrees(without_ff):.4f} deg without")
    # Measured on MuJoCo 4.0.1: 0.168 deg with, 6.95 deg without. Bounds at about 3x and 1/2.
    assert np.degrees(with_ff) < 0.5
    assert np.degrees(without_ff) > 3.5


def test_failed_init_at_mjdata_raises_once_and_frees():
    """An init that fails in mj_makeData, after the model compiled (here: a finer timestep than the
    delay lines were sized for): one error naming the keys, each time, and nothing kept (the
    plugin frees the mjData as MuJoCo's own -1 path does, then raises the reason)."""
    import resource
    m = load_scene()
    m.opt.timestep = 0.0005
    rss = []
    for n in range(300):
        with pytest.raises(Exception) as info:
            mujoco.MjData(m)
        if n in (50, 299):
            rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)  # KiB
    msg = str(info.value)
    assert msg.count("config keys 'command_latency', 'telemetry_latency' need") == 1, msg
    # An mjData is about 1 MB: 250 kept would be 250 MB; allow 20 MB of allocator noise.
    assert rss[1] - rss[0] < 20_000, rss
    m.opt.timestep = 0.001
    mujoco.mj_step(m, mujoco.MjData(m))  # the model is unharmed
