"""The installed wheel, from inside its virtual environment (tests/install/wheel_test.sh runs it
from a folder outside the repository, with `python -I`: no PYTHONPATH, no checkout on the path).

  python -I wheel_check.py VERSION DUALHEX_SIM SOURCE_DIR

Checks, each failing with exit 1 and the check named:
  1. `import dualhex, mujoco` gives the installed package (not the checkout), its version is
     VERSION, the MuJoCo it requires (dualhex.__mujoco_version__, the wheel's Requires-Dist
     mujoco-core==X) is the one imported, and the plugin, models and scenarios are the bundled ones;
  2. `import dualhex` alone registered the plugin: mujoco loads the installed scene.xml, whose
     vehicle is the dualhex.vehicle plugin, without load_plugin();
  3. that scene hovers: at 1 m with the rotors at hover speed, 3 s to settle, then 2 s within
     1 mm of the reference (as tests/install/consumer/hover.c, which says why);
  4. dualhex.run of the installed scenarios/yaw_turn.xml passes its expectations, names the
     installed file and writes trace.csv and summary.json, and its metrics equal bit for bit those
     of DUALHEX_SIM (the build tree's dualhex-sim) on SOURCE_DIR/scenarios/yaw_turn.xml: same
     sources, compiler flags and libmujoco give the same doubles (the project's reproducibility);
  5. one libmujoco in the process (the mujoco-core package's) and the bundled plugin library;
  6. plain `import mujoco` (no dualhex in the script, warnings about plugin entry points fatal)
     loads the plugin through the wheel's entry point (pyproject.toml, group mujoco.plugins):
     `python -m dualhex --models` names the installed models, whose scene.xml loads, resets to its
     "hover" key and hovers (3 s to settle, then 2 s within 1 mm of the reference);
  7. the samples of SOURCE_DIR's README.md and plugin/README.md marked
     <!-- run-by: tests/install/wheel_check.py ... --> run here and exit 0
     (tests/python/test_readme_samples.py runs the others in the checkout);
  8. `python -m mujoco.viewer --mjcf=<installed scene.xml>` under Xvfb is still running after
     8 s with nothing on stderr that says it failed, and the viewer's own loader
     (mujoco.viewer._file_loader, what --mjcf calls) loads that scene after `import mujoco.viewer`
     alone (the viewer shows a load error in its window, not on stderr).
"""

import importlib.metadata
import importlib.util
import json
import os
import re
import subprocess
import sys
import time


def fail(msg):
    print(f"wheel_check: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def check_installed(version, source_dir):
    import dualhex
    import mujoco

    pkg = os.path.dirname(os.path.abspath(dualhex.__file__))
    if not os.path.realpath(pkg).startswith(os.path.realpath(sys.prefix) + os.sep):
        fail(f"dualhex imported from {pkg}, not from the virtual environment {sys.prefix}")
    if os.path.realpath(pkg).startswith(os.path.realpath(source_dir) + os.sep):
        fail(f"dualhex imported from the checkout: {pkg}")
    if dualhex.__version__ != version:
        fail(f"dualhex.__version__ is {dualhex.__version__!r}, VERSION says {version!r}")
    if dualhex.__mujoco_version__ != mujoco.__version__:
        fail(f"dualhex.__mujoco_version__ {dualhex.__mujoco_version__} but mujoco {mujoco.__version__} is imported")
    pin = f"mujoco-core=={dualhex.__mujoco_version__}"
    requires = importlib.metadata.requires("dualhex") or []
    if pin not in requires:
        fail(f"the wheel's Requires-Dist {requires} lacks {pin}")
    expected = {
        "plugin_path": os.path.join(pkg, "lib", "libdualhex_plugin.so"),
        "models_dir": os.path.join(pkg, "share", "models"),
        "scenarios_dir": os.path.join(pkg, "share", "scenarios"),
    }
    for name, path in expected.items():
        got = getattr(dualhex, name)()
        if got != path:
            fail(f"dualhex.{name}() is {got}, expected the bundled {path}")
    print(f"wheel_check: dualhex {dualhex.__version__} (MuJoCo {dualhex.__mujoco_version__}) from {pkg}")
    return dualhex, mujoco


def check_hover(dualhex, mujoco):
    scene = os.path.join(dualhex.models_dir(), "scene.xml")
    try:  # no dualhex.load_plugin(): `import dualhex` registered it
        m = mujoco.MjModel.from_xml_path(scene)
    except ValueError as e:
        fail(f"mujoco cannot load {scene} after `import dualhex` (plugin not registered?): {e}")
    d = mujoco.MjData(m)
    hover_z = 1.0  # m, reference height of the composite centre of mass
    hover_speed = 1581.9  # rad/s: each rotor lifts a sixth of the weight (hover.c)
    settle, duration, tolerance = 3.0, 2.0, 1e-3  # s, s, m (hover.c says why)
    fuselage = m.body("fuselage").id
    d.qpos[m.jnt_qposadr[m.body_jntadr[fuselage]] + 2] = hover_z
    ref = d.mocap_pos[m.body_mocapid[m.body("reference").id]]
    ref[:] = (0.0, 0.0, hover_z)
    for a in range(m.nu):  # the rotor speeds are the actuators' activations
        if m.actuator_actnum[a] == 1:
            d.act[m.actuator_actadr[a]] = hover_speed
    mujoco.mj_forward(m, d)
    for _ in range(round(settle / m.opt.timestep)):
        mujoco.mj_step(m, d)
    max_err = 0.0
    steps = round(duration / m.opt.timestep)
    for _ in range(steps):
        mujoco.mj_step(m, d)
        mujoco.mj_forward(m, d)  # subtree_com of the state mj_step reached
        max_err = max(max_err, float(sum((d.subtree_com[fuselage] - ref) ** 2)) ** 0.5)
    warned = [i for i in range(len(d.warning)) if d.warning[i].number > 0]
    if warned:
        fail(f"MuJoCo warnings during the hover: {[mujoco.mjtWarning(i).name for i in warned]}")
    print(f"wheel_check: hover {steps * m.opt.timestep:.3f} s after a {settle:.3f} s settle, "
          f"max |CoM - reference| = {max_err * 1e3:.6f} mm (limit {tolerance * 1e3:.3f} mm)")
    if not max_err < tolerance:
        fail("the installed scene does not hold the hover")


def check_run(dualhex, sim, source_dir):
    scenario = os.path.join(dualhex.scenarios_dir(), "yaw_turn.xml")
    result = dualhex.run(scenario, out_dir="wheel_run")
    print(f"wheel_check: dualhex.run: {result.verdict.splitlines()[0]}")
    if not result.passed:
        fail(f"dualhex.run({scenario}) failed its expectations: {result.verdict}")
    if result.summary["file"] != scenario:
        fail(f"the run's summary names {result.summary['file']}, not the installed {scenario}")
    for f in ("trace.csv", "summary.json"):
        if not os.path.getsize(os.path.join("wheel_run", f)):
            fail(f"dualhex.run wrote no wheel_run/{f}")
    subprocess.run([sim, "run", os.path.join(source_dir, "scenarios", "yaw_turn.xml"), "--out", "sim_run",
                    "--quiet"], check=True)
    with open(os.path.join("sim_run", "summary.json")) as f:
        sim_metrics = json.load(f)["metrics"]
    differ = sorted(k for k in set(sim_metrics) | set(result.metrics) if sim_metrics.get(k) != result.metrics.get(k))
    if differ:
        fail("the wheel's run differs from the build tree's dualhex-sim in: " +
             ", ".join(f"{k} {result.metrics.get(k)!r} != {sim_metrics.get(k)!r}" for k in differ) +
             f" (the wheel is built from the sources now; is {sim} built from them too? "
             "scripts/test.sh builds it before ctest)")
    print(f"wheel_check: its {len(sim_metrics)} metrics equal dualhex-sim's bit for bit")


def check_libraries(dualhex, mujoco):
    with open("/proc/self/maps") as f:
        mapped = {line.split()[-1] for line in f if "/" in line}
    mujoco_dir = os.path.dirname(os.path.abspath(mujoco.__file__))
    libmujoco = {p for p in mapped if os.path.basename(p).startswith("libmujoco.so")}
    if libmujoco != {os.path.join(mujoco_dir, f"libmujoco.so.{mujoco.__version__}")}:
        fail(f"libmujoco in the process: {sorted(libmujoco)}; expected only the one in {mujoco_dir}")
    plugins = {p for p in mapped if os.path.basename(p).startswith("libdualhex_plugin")}
    if plugins != {dualhex.plugin_path()}:
        fail(f"plugin libraries in the process: {sorted(plugins)}; expected {dualhex.plugin_path()}")


PLAIN_MUJOCO = r"""
import subprocess, sys
import mujoco  # the only import: the wheel's entry point loads the plugin
if "dualhex._mujoco_plugin" not in sys.modules:
    sys.exit("wheel_check: `import mujoco` did not run the entry point dualhex._mujoco_plugin:load")
models = subprocess.run([sys.executable, "-I", "-m", "dualhex", "--models"], capture_output=True, text=True,
                        check=True).stdout.strip()
m = mujoco.MjModel.from_xml_path(models + "/scene.xml")
d = mujoco.MjData(m)
mujoco.mj_resetDataKeyframe(m, d, m.key("hover").id)
fuselage = m.body("fuselage").id
ref = d.mocap_pos[m.body_mocapid[m.body("reference").id]].copy()
key_err = 0.0
for _ in range(2000):  # 2 s from the key
    mujoco.mj_step(m, d)
    key_err = max(key_err, float(((d.xpos[fuselage] - m.key("hover").qpos[:3]) ** 2).sum()) ** 0.5)
for _ in range(1000):  # 3 s settled in all
    mujoco.mj_step(m, d)
err = 0.0
for _ in range(2000):  # then 2 s
    mujoco.mj_step(m, d)
    mujoco.mj_forward(m, d)
    err = max(err, float(((d.subtree_com[fuselage] - ref) ** 2).sum()) ** 0.5)
print(f"wheel_check: plain `import mujoco`: {models}/scene.xml loaded; 2 s from the hover key: max "
      f"|fuselage - key| = {key_err * 1e3:.4f} mm; after 3 s, 2 s within {err * 1e3:.4f} mm of the reference")
sys.exit(0 if err < 1e-3 else "wheel_check: the hover from plain `import mujoco` is off by more than 1 mm")
"""


def check_plain_mujoco():
    r = subprocess.run([sys.executable, "-I", "-W", "error::RuntimeWarning", "-c", PLAIN_MUJOCO],
                       capture_output=True, text=True, timeout=120)
    sys.stdout.write(r.stdout)
    if r.returncode != 0:
        fail(f"a script with only `import mujoco` (exit {r.returncode}):\n{r.stderr}")
    return r.stdout


RUN_BY = re.compile(r"^\s*<!--\s*run-by:\s*tests/install/wheel_check\.py\b.*-->\s*$")


def readme_samples(source_dir):
    """(file:line, code) of every ```python block marked run-by: tests/install/wheel_check.py."""
    out = []
    for rel in ("README.md", os.path.join("plugin", "README.md")):
        with open(os.path.join(source_dir, rel)) as f:
            lines = f.read().splitlines()
        for i, line in enumerate(lines):
            if not RUN_BY.match(line):
                continue
            j = i + 1
            while j < len(lines) and not lines[j].strip():
                j += 1
            fence = re.match(r"^(\s*)```python\s*$", lines[j]) if j < len(lines) else None
            if not fence:
                fail(f"{rel}:{i + 1}: a run-by marker not on a ```python block")
            indent, body, j = fence.group(1), [], j + 1
            while j < len(lines) and lines[j].strip() != "```":
                body.append(lines[j][len(indent):])
                j += 1
            out.append((f"{rel}:{i + 2}", "\n".join(body) + "\n"))
    return out


def check_readme_samples(source_dir):
    samples = readme_samples(source_dir)
    if not samples:
        fail("no README sample is marked run-by: tests/install/wheel_check.py")
    for where, code in samples:
        r = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            fail(f"the README sample {where} (exit {r.returncode}):\n{code}\n{r.stdout}{r.stderr}")
        print(f"wheel_check: README sample {where} ran: {r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ''}")


def check_viewer(dualhex):
    scene = os.path.join(dualhex.models_dir(), "scene.xml")
    r = subprocess.run([sys.executable, "-I", "-W", "error::RuntimeWarning", "-c",
                        "import sys, mujoco.viewer; m, d, _ = mujoco.viewer._file_loader(sys.argv[1])(); "
                        "print(m.nu, m.nkey)", scene], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        fail(f"mujoco.viewer's loader cannot load {scene}:\n{r.stderr}")
    # tests/xvfb_display.py, by path: this script runs in the wheel's fresh environment.
    spec = importlib.util.spec_from_file_location(
        "xvfb_display", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "xvfb_display.py"))
    xvfb_display = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(xvfb_display)
    try:
        display = xvfb_display.virtual_display()
        name = display.__enter__()
    except RuntimeError as e:
        fail(str(e))
    try:
        env = dict(os.environ, DISPLAY=name)
        cmd = [sys.executable, "-m", "mujoco.viewer", f"--mjcf={scene}"]
        viewer = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seconds = 8.0
        time.sleep(seconds)
        alive = viewer.poll() is None
        viewer.terminate()
        try:
            out, err = viewer.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            viewer.kill()
            out, err = viewer.communicate()
    finally:
        display.__exit__(None, None, None)
    bad = [w for w in ("Traceback", "Error", "Failed to load mujoco plugin", "not found") if w in err]
    if not alive or bad:
        fail(f"`{' '.join(cmd)}` {'exited ' + str(viewer.returncode) if not alive else 'wrote ' + str(bad)} "
             f"within {seconds} s:\n{out}{err}")
    print(f"wheel_check: `python -m mujoco.viewer --mjcf=<installed scene.xml>` ran {seconds:.0f} s under Xvfb, "
          f"stderr clean; its loader loads the scene (nu, nkey = {r.stdout.strip()})")


def main():
    if len(sys.argv) != 4:
        print("usage: python -I wheel_check.py VERSION DUALHEX_SIM SOURCE_DIR", file=sys.stderr)
        sys.exit(2)
    version, sim, source_dir = sys.argv[1:]
    dualhex, mujoco = check_installed(version, source_dir)
    check_hover(dualhex, mujoco)
    check_run(dualhex, sim, source_dir)
    check_libraries(dualhex, mujoco)
    check_plain_mujoco()
    check_readme_samples(source_dir)
    check_viewer(dualhex)
    print("wheel_check: all checks passed")


if __name__ == "__main__":
    main()
