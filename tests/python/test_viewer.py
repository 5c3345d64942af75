"""The interactive viewer (python/dualhex/viewer.py, scripts/view.sh).

1. Under Xvfb (Debian's xvfb, installed by scripts/setup.sh): `scripts/view.sh SCENARIO
   --duration S --screenshot PNG` runs the managed viewer, writes its window and exits 0; the
   picture shows the vehicle and changes between two times.
2. Without a window: what the viewer flies. Its reference driver (the mjcb_passive callback)
   writes the reference before the plugin reads it, and a scenario flown that way is the
   runner's flight (dualhex-sim run, DUALHEX_SIM or build/apps/dualhex-sim, and dualhex.run's
   unrounded trace); the viewer's reset returns to the scenario's start; a drag of the ghost
   moves the reference.
"""

import csv
import os
import re
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from PIL import Image

import dualhex
from dualhex import viewer

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import xvfb_display  # noqa: E402  (tests/xvfb_display.py)

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENARIOS = os.path.join(REPO, "scenarios")
VIEW = os.path.join(REPO, "scripts", "view.sh")


@pytest.fixture(scope="module")
def xvfb():
    try:
        with xvfb_display.virtual_display() as display:
            yield display
    except RuntimeError as e:
        pytest.fail(str(e), pytrace=False)


def screenshot(display, tmp_path, scenario, seconds):
    png = tmp_path / f"{scenario}_{seconds}.png"
    env = dict(os.environ, DISPLAY=display)
    r = subprocess.run([VIEW, os.path.join(SCENARIOS, scenario + ".xml"), "--duration", str(seconds),
                        "--screenshot", str(png)], capture_output=True, text=True, timeout=180, env=env)
    print(f"\nview.sh {scenario} --duration {seconds}: rc {r.returncode}\n{r.stdout}{r.stderr}")
    assert r.returncode == 0, r.stderr
    shown = float(re.search(r"the window at t = ([0-9.]+) s", r.stdout).group(1))
    # The picture is the state at the physics step at S (time summed in 1 ms steps: rounding).
    assert abs(shown - seconds) < 1e-9
    return np.asarray(Image.open(png).convert("RGB")).astype(int)


def vehicle_pixels(img):
    """Pixels of the vehicle's colours: dark (frames, legs, fuselage; the floor, sky and
    ghost are light), the top props' blue and the bottom props' orange over the background."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    dark = (img.max(axis=2) < 70)
    blue = (b - r > 80)
    orange = (r - b > 60) & (g > b)
    return dark, blue, orange


def test_screenshot_shows_the_vehicle_and_changes(xvfb, tmp_path):
    early = screenshot(xvfb, tmp_path, "paper_circle", 0.2)  # standing on the floor, rotors spinning up
    late = screenshot(xvfb, tmp_path, "paper_circle", 2.0)   # climbing to the circle
    for img in (early, late):
        h, w, _ = img.shape
        # The viewer's window: two thirds of the 1024x768 screen.
        assert (w, h) == (682, 512), (w, h)
        assert img.std() > 20  # not blank: floor, sky, vehicle
        dark, blue, orange = vehicle_pixels(img)
        # The chase camera rides with the vehicle: its dark frame is in the middle half of the
        # picture, and both frames' props are there. The counts are far above zero and far
        # below the picture (1 % of it would be 3500 pixels), so a missing vehicle or a
        # picture of one colour fails.
        centre = dark[h // 4:3 * h // 4, w // 4:3 * w // 4].sum()
        print(f"dark pixels {dark.sum()} ({centre} in the middle), blue {blue.sum()}, orange {orange.sum()}")
        assert 300 < centre and dark.sum() < 0.2 * h * w
        assert 100 < blue.sum() < 0.2 * h * w and 100 < orange.sum() < 0.2 * h * w
    changed = (np.abs(early - late).max(axis=2) > 30).mean()
    print(f"pixels changed between 0.2 s and 2.0 s: {changed:.1%}")
    # The vehicle climbed 1.2 m and the reference ghost came into view: the floor under the
    # camera and the ghost differ; an unchanged picture (a frozen viewer) fails.
    assert changed > 0.05


def test_reference_callback_runs_before_the_controller():
    """The flight whose reference the viewer's mjcb_passive callback writes is the flight whose
    reference is written before each mj_step: the callback runs before the plugin reads it."""
    path = os.path.join(SCENARIOS, "waypoints.xml")
    a = viewer.Flight(path)
    b = viewer.Flight(path)
    mujoco.set_mjcb_passive(a)
    try:
        mujoco.mj_step(a.m, a.d, nstep=3000)
    finally:
        mujoco.set_mjcb_passive(None)
    for _ in range(3000):
        b.write_reference(b.d)
        b.apply_pushes(b.d)
        mujoco.mj_step(b.m, b.d)
    assert a.d.time == b.d.time and np.array_equal(a.d.qpos, b.d.qpos)  # exact
    assert np.array_equal(a.d.plugin_state, b.d.plugin_state)


def vehicle_com(m, d, root):
    """The composite centre of mass as the runner's trace computes it (plugin/src/
    ideal_measurement.cc, vehicle_com_W: sum of m_b xipos_b in body order, over the mass):
    MuJoCo's subtree_com sums the same terms leaves first, a few ulp away."""
    mass, pc = 0.0, np.zeros(3)
    for b in range(1, m.nbody):
        if m.body_rootid[b] == root:
            mass += m.body_mass[b]
            pc = pc + m.body_mass[b] * d.xipos[b]
    return pc / mass


def fly_like_the_runner(scenario, times):
    """The viewer's flight sampled at `times`: composite centre of mass (MuJoCo's subtree_com
    and the runner's sum) and rotor speeds."""
    f = viewer.Flight(scenario)
    m, d = f.m, f.d
    rotors = [m.actuator_actadr[m.actuator(f"rotor{i}").id] for i in range(1, 7)]
    out = []
    mujoco.set_mjcb_passive(f)
    try:
        for t in times:
            while d.time < t - 0.5 * m.opt.timestep:
                mujoco.mj_step(m, d)
            mujoco.mj_forward(m, d)  # the runner samples after an mj_forward too
            out.append(np.concatenate([d.subtree_com[f.fuselage], d.act[rotors], vehicle_com(m, d, f.fuselage)]))
    finally:
        mujoco.set_mjcb_passive(None)
    return np.array(out)


def runner():
    exe = os.environ.get("DUALHEX_SIM") or os.path.join(REPO, "build", "apps", "dualhex-sim")
    if not os.access(exe, os.X_OK):
        pytest.fail(f"dualhex-sim not found at {exe}: set DUALHEX_SIM (ctest does) or build the project",
                    pytrace=False)
    return exe


@pytest.mark.parametrize("scenario", ["waypoints", "push_recovery", "rotor_failure"])
def test_viewer_flies_the_runners_flight(scenario, tmp_path):
    """waypoints: a moving reference with an attitude schedule; push_recovery: a push;
    rotor_failure: a fault; all start airborne with the rotors at hover (the runner's
    start_at_speed, in the runner's initial state)."""
    path = os.path.join(SCENARIOS, scenario + ".xml")
    r = subprocess.run([runner(), "run", "-q", path, "-o", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(tmp_path / "trace.csv") as fh:
        rows = list(csv.DictReader(fh))
    mine = fly_like_the_runner(path, [float(row["t"]) for row in rows])[:, :9]
    theirs = np.array([[float(row[c]) for c in ("x", "y", "z", "omega_1", "omega_2", "omega_3", "omega_4",
                                                 "omega_5", "omega_6")] for row in rows])
    rel = np.abs(mine - theirs) / np.maximum(1.0, np.abs(theirs))
    print(f"\n{scenario}: {len(rows)} trace rows, largest difference {rel.max():.2e} (relative above 1)")
    # trace.csv prints 9 significant digits (%.9g): 5e-9 of the value is its rounding. The
    # reference through the ghost, the pushes as qfrc_applied and the runner's initial state
    # give the runner's flight to that precision (a 1 ms shift of the reference or of a push
    # alone gives 1e-4 m).
    assert rel.max() < 1e-8


def test_viewer_flies_paper_circle_exactly():
    """paper_circle (a take-off from the floor, then the circle), the scenario whose Python
    copy of the parser, reference and initial state drifted 0.1 mm from the runner's by 7-11 s:
    against dualhex.run's trace (the doubles trace.csv is printed from, by the runner of
    dualhex-sim run), over the first 12 s."""
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, "paper_circle.xml"))
    sc.duration = 12.0
    trace = dualhex.run(sc).trace
    theirs = np.column_stack([trace[c] for c in ("x", "y", "z")])
    omega = np.column_stack([trace[f"omega_{i}"] for i in range(1, 7)])
    mine = fly_like_the_runner(sc, trace["t"])
    err = np.abs(mine[:, :3] - theirs).max()
    print(f"\npaper_circle: {len(theirs)} trace rows over 12 s, largest difference of subtree_com "
          f"{err:.3e} m, of the runner's sum {np.abs(mine[:, 9:] - theirs).max():.3e} m, "
          f"of the rotor speeds {np.abs(mine[:, 3:9] - omega).max():.3e} rad/s")
    # Bit for bit: the same model, plugin settings, initial state and reference (a level one:
    # the ghost's quaternion is the identity, no round-off on its way to the controller), so
    # the same flight; the position computed as the trace does is the trace's.
    assert np.array_equal(mine[:, 3:9], omega)
    assert np.array_equal(mine[:, 9:], theirs)
    # MuJoCo's subtree_com of that same state sums in another order: a few ulp (1e-15 m).
    assert err < 1e-9


def test_reset_returns_to_the_scenario_start():
    path = os.path.join(SCENARIOS, "push_recovery.xml")
    f = viewer.Flight(path)
    fresh = viewer.Flight(path)
    try:
        mujoco.set_mjcb_passive(fresh)
        mujoco.mj_forward(fresh.m, fresh.d)  # as the viewer does after loading
        start = (fresh.d.qpos.copy(), fresh.d.act.copy(), fresh.d.plugin_state.copy())
        mujoco.mj_step(fresh.m, fresh.d, nstep=3500)
        mujoco.set_mjcb_passive(f)
        mujoco.mj_forward(f.m, f.d)
        mujoco.mj_step(f.m, f.d, nstep=3500)  # through the push
        mujoco.mj_resetData(f.m, f.d)  # what the viewer's backspace does, then mj_forward
        mujoco.mj_forward(f.m, f.d)
        # Exact: the reset restored the scenario's initial state (mj_resetData alone would give
        # the model's: the vehicle standing at the origin, rotors at rest).
        assert f.d.time == 0.0 and np.array_equal(f.d.qpos, start[0])
        assert np.array_equal(f.d.act, start[1]) and np.array_equal(f.d.plugin_state, start[2])
        mujoco.mj_step(f.m, f.d, nstep=3500)
    finally:
        mujoco.set_mjcb_passive(None)
    assert np.array_equal(f.d.qpos, fresh.d.qpos)  # exact: the flight after a reset is the first one


def test_dragging_the_ghost_moves_the_reference():
    f = viewer.Flight(os.path.join(SCENARIOS, "waypoints.xml"))
    m, d = f.m, f.d
    mujoco.set_mjcb_passive(f)
    try:
        mujoco.mj_step(m, d, nstep=1000)
        d.mocap_pos[f.mocap] += [0.0, 0.3, 0.0]  # the viewer applying a drag between steps
        mujoco.mj_step(m, d, nstep=5000)
        mujoco.mj_forward(m, d)
    finally:
        mujoco.set_mjcb_passive(None)
    p = f.reference(d.time)[0]
    err = d.subtree_com[f.fuselage] - (p + [0.0, 0.3, 0.0])
    print(f"\nghost dragged 0.3 m in y: offset kept {f.offset_p}, vehicle off the moved reference by {err} m")
    assert np.array_equal(f.offset_p, [0.0, 0.3, 0.0])
    assert np.linalg.norm(err) < 0.01  # the waypoints' 10 mm tracking limit (scenario's position_max)


def test_scenario_errors_name_the_place(tmp_path):
    """The runner's parser reads the scenario: its message, naming file, line and field."""
    bad = tmp_path / "bad.xml"
    model = os.path.join(REPO, "models", "scene.xml")
    bad.write_text(f'<scenario name="x">\n  <model file="{model}"/>\n  <initial position="1 2"/>\n'
                   '  <reference><setpoint/></reference>\n</scenario>\n')
    with pytest.raises(ValueError) as info:
        viewer.Flight(str(bad))
    assert str(info.value).startswith(f"{bad}:3: initial") and "position" in str(info.value), info.value
    r = subprocess.run([VIEW, str(bad)], capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, DISPLAY=":0"))
    assert r.returncode == 1 and str(info.value) in r.stderr, r.stderr


def test_the_viewers_model_is_the_runners():
    """The model comes from the runner (its plugin config and the variant's imperfections
    included); a model of another size is refused with a message naming both sizes."""
    path = os.path.join(SCENARIOS, "waypoints.xml")
    nominal, imperfect = viewer.Flight(path), viewer.Flight(path, "imperfect")
    # The imperfect vehicle's centres of mass (5 mm), drag ratios (gears) and hinge friction.
    assert np.abs(nominal.m.body_ipos - imperfect.m.body_ipos).max() > 1e-3
    assert np.abs(nominal.m.actuator_gear - imperfect.m.actuator_gear).max() > 1e-4
    assert np.abs(nominal.m.dof_frictionloss - imperfect.m.dof_frictionloss).max() > 1e-3
    other = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><freejoint/><geom size='.1'/></body></worldbody></mujoco>")
    other_data = mujoco.MjData(other)
    with pytest.raises(ValueError, match="does not match the runner's: state size"):
        nominal.start.attach(other._address, other_data._address)
