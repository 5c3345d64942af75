"""The Python package dualhex (python/dualhex/) against dualhex-sim, as a user calls both.

Known answers: `dualhex-sim run` of the same file is the reference. The summary must be the
same dict (bar the wall-clock timing); each trace column, printed as trace.csv prints it
(%.6f for t, %.9g for the rest), must be the file's text exactly, and a run that writes the
files must give the same doubles bit for bit as one that does not. Tolerance: none anywhere:
both are the same C++ runner on the same inputs.

Environment (tests/python/CMakeLists.txt sets it for ctest): PYTHONPATH=python/,
DUALHEX_BUILD_DIR (the build tree under test), DUALHEX_SIM (its dualhex-sim).
Run:  PYTHONPATH=python DUALHEX_BUILD_DIR=build DUALHEX_SIM=build/apps/dualhex-sim \\
      .venv/bin/python -m pytest -q tests/python/test_api.py
"""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import dualhex

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENARIOS = os.path.join(REPO, "scenarios")
SIM = os.environ.get("DUALHEX_SIM") or os.path.join(dualhex.build_dir(), "apps", "dualhex-sim")


def short_scenario(tmp_path, source, name, duration, settle=0.0):
    """SOURCE (a file of scenarios/) cut to DURATION s, written to tmp_path/NAME.xml with its
    model path made absolute (so the copy flies the same model from another folder)."""
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, source))
    sc.set("model", "file", sc.model_path)
    sc.settle_time = settle
    sc.duration = duration
    sc.name = name
    path = tmp_path / f"{name}.xml"
    path.write_text(sc.to_xml())
    return str(path)


def cli(*args):
    return subprocess.run([SIM, *args], capture_output=True, text=True)


def read_csv(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return header, rows


def without_timing(summary):
    return {k: v for k, v in summary.items() if k != "timing"}


def bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


@pytest.fixture(scope="module")
def circle_file(tmp_path_factory):
    """2.5 s of the paper circle with modelled sensors (noise, estimator: most trace columns
    move), started in the air on the circle, with a push added: a file both dualhex-sim and
    dualhex read."""
    tmp = tmp_path_factory.mktemp("circle")
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, "paper_circle_sensors.xml"))
    sc.set("model", "file", sc.model_path)
    sc.settle_time = 0.5
    sc.duration = 2.5
    sc.set("initial", "position", (1.3, 3.5, 1.5))
    sc.set("initial", "on_ground", False)
    sc.set("initial", "attitude", None)
    sc.add_push(1.5, 0.3, force=(0.5, -0.25, 0.0))
    path = tmp / "circle.xml"
    path.write_text(sc.to_xml())
    return str(path)


CASES = {"default": (None, []), "imperfect+gain": ("imperfect", ["body.kp_position.x=3"])}


@pytest.mark.parametrize("case", CASES)
def test_run_equals_dualhex_sim_run(circle_file, tmp_path, case):
    vehicle, gains = CASES[case]
    args = ["run", circle_file, "--out", str(tmp_path / "cli"), "--quiet"]
    args += ["--vehicle", vehicle] if vehicle else []
    for g in gains:
        args += ["--gain", g]
    r = cli(*args)
    assert r.returncode in (0, 1), r.stderr

    sc = dualhex.Scenario.load(circle_file)
    for g in gains:
        sc.set_gain(*g.split("="))
    result = dualhex.run(sc, vehicle=vehicle)

    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without_timing(result.summary) == without_timing(summary)
    assert result.exit_code == r.returncode
    assert result.verdict.split(" position RMS")[0] == r.stdout.split(" position RMS")[0]

    header, rows = read_csv(tmp_path / "cli" / "trace.csv")
    assert list(result.trace) == header == dualhex.trace_columns()
    for k, name in enumerate(header):
        column = result.trace[name]
        assert column.shape == (len(rows),), name
        fmt = "%.6f" if name == "t" else "%.9g"
        assert [fmt % v for v in column] == [row[k] for row in rows], name


def test_out_dir_writes_what_dualhex_sim_writes(circle_file, tmp_path):
    assert cli("run", circle_file, "--out", str(tmp_path / "cli"), "--quiet").returncode in (0, 1)
    in_memory = dualhex.run(circle_file)
    written = dualhex.run(circle_file, out_dir=tmp_path / "py")
    assert written.out_dir == str(tmp_path / "py")
    # The same bytes in trace.csv; summary.json differs only in its wall-clock lines.
    assert (tmp_path / "py" / "trace.csv").read_bytes() == (tmp_path / "cli" / "trace.csv").read_bytes()
    py_json = json.loads((tmp_path / "py" / "summary.json").read_text())
    cli_json = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without_timing(py_json) == without_timing(cli_json) == without_timing(written.summary)
    assert py_json["timing"] == written.summary["timing"]
    # Writing the files does not change a bit of what the run computes.
    assert without_timing(in_memory.summary) == without_timing(written.summary)
    for name in in_memory.trace:
        assert np.array_equal(bits(in_memory.trace[name]), bits(written.trace[name])), name
    # Nothing is written without out_dir.
    assert in_memory.out_dir is None


def test_batch_jobs_do_not_change_results(tmp_path):
    files = [short_scenario(tmp_path, "yaw_turn.xml", "yaw_short", 1.5),
             short_scenario(tmp_path, "push_recovery.xml", "push_short", 2.0),
             short_scenario(tmp_path, "level_translation.xml", "translation_short", 1.5)]
    one = dualhex.batch(files, jobs=1, out_dir=tmp_path / "j1")
    two = dualhex.batch(files, jobs=2, out_dir=tmp_path / "j2")
    assert [r["name"] for r in one.runs] == ["yaw_short", "push_short", "translation_short"]

    def table(b):
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in b.runs]

    assert table(one) == table(two)
    assert one.exit_code == two.exit_code
    for r in one.runs:
        a = (tmp_path / "j1" / r["name"] / "trace.csv").read_bytes()
        assert a == (tmp_path / "j2" / r["name"] / "trace.csv").read_bytes(), r["name"]
    # A batch row is the run's own summary: the same metrics as dualhex.run of that file.
    alone = dualhex.run(files[1])
    for metric, value in one.runs[1]["metrics"].items():
        assert value == alone.metrics[metric], metric
    # Without out_dir the table comes back and nothing is kept.
    kept = dualhex.batch(files[:1], jobs=2)
    assert kept.out_dir is None and table(kept) == table(one)[:1]
    # traces=False (--no-trace): the same table, and no trace.csv written.
    lean = dualhex.batch(files, jobs=2, out_dir=tmp_path / "lean", traces=False)
    assert table(lean) == table(one)
    assert not any((tmp_path / "lean" / r["name"] / "trace.csv").exists() for r in lean.runs)
    assert all((tmp_path / "lean" / r["name"] / "summary.json").exists() for r in lean.runs)


def test_batch_bad_input_names_the_file(tmp_path):
    bad = tmp_path / "bad.xml"
    model = os.path.join(REPO, "models", "scene.xml")
    bad.write_text(f'<scenario name="bad"><model file="{model}"/><simulation duration="-1"/></scenario>')
    with pytest.raises(ValueError, match=r"bad\.xml:1: simulation/duration: -1 is out of range"):
        dualhex.batch([str(bad)], jobs=2)
    with pytest.raises(FileNotFoundError, match="missing.xml"):
        dualhex.batch([str(tmp_path / "missing.xml")])


def test_gain_change_changes_the_flight(tmp_path):
    path = short_scenario(tmp_path, "push_recovery.xml", "push_gain", 4.0)
    base = dualhex.run(path)
    sc = dualhex.Scenario.load(path)
    sc.set_gain("body.kp_position.y", 1.0)
    soft = dualhex.run(sc)
    assert soft.summary["gain_overrides"] == {"body.kp_position.y": 1.0}
    assert sc.gain_overrides == {"body.kp_position.y": 1.0}
    # The push is along y: a softer y position loop lets it carry the vehicle further.
    assert soft.metrics["position_max_m"] > base.metrics["position_max_m"]
    # An edit after set_gain keeps the override (applied again after the file, as --gain is).
    sc.duration = 3.5
    assert sc.gain_overrides == {"body.kp_position.y": 1.0} and sc.duration == 3.5


@pytest.mark.parametrize("gain", ["no_such_gain=1", "body.kp_position.x=-1", "body.kp_position.x=abc"])
def test_bad_gain_raises_the_runners_message(circle_file, tmp_path, gain):
    r = cli("run", circle_file, "--out", str(tmp_path), "--gain", gain)
    assert r.returncode == 2
    cli_message = r.stderr.strip().removeprefix("dualhex-sim: error: ")
    sc = dualhex.Scenario.load(circle_file)
    name, value = gain.split("=")
    with pytest.raises(ValueError) as e:
        sc.set_gain(name, value)
    assert str(e.value) == cli_message
    assert sc.gain_overrides == {}


def test_edits_are_checked_by_the_parser(tmp_path):
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, "yaw_turn.xml"))
    sc.set("model", "file", sc.model_path)  # so that a copy elsewhere reads the same model
    before = sc.to_xml()
    # The message the parser gives for the same value in a file (bar the line number).
    bad = tmp_path / "bad.xml"
    bad.write_text(before.replace('duration="7"', 'duration="-1"'))
    with pytest.raises(ValueError) as from_file:
        dualhex.Scenario.load(bad)
    with pytest.raises(ValueError) as from_edit:
        sc.duration = -1
    def field(message):
        return message.split(": ", 1)[1]
    assert field(str(from_edit.value)) == field(str(from_file.value))
    assert "simulation/duration: -1 is out of range; allowed: (0, 3600] s" in str(from_edit.value)
    assert str(from_edit.value).startswith(sc.file + ":")
    assert sc.to_xml() == before and sc.duration == 7.0  # a refused edit changes nothing

    with pytest.raises(ValueError, match=r"circle/radius: -1 is out of range; allowed: \(0, 100\] m"):
        sc.reference = dualhex.Circle(center=(0, 0, 1.5), radius=-1)
    with pytest.raises(ValueError, match=r"vehicle/variant"):
        sc.vehicle = "heavy"
    with pytest.raises(ValueError, match=r"push/force"):
        sc.add_push(1.0, 0.5, force=(1e6, 0, 0))
    with pytest.raises(TypeError):
        sc.reference = (0, 0, 1)
    assert sc.to_xml() == before


def test_reference_vehicle_and_pushes(tmp_path):
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, "yaw_turn.xml"))
    assert sc.reference == dualhex.Setpoint(position=(0.0, 0.0, 1.5))
    assert [k.yaw for k in sc.attitude] == [0.0, 180.0]
    sc.duration = 1.0
    sc.reference = dualhex.Line((0, 0, 1.5), (0.2, 0, 1.5), t_start=0.2, duration=0.5)
    sc.attitude = None
    sc.vehicle = "imperfect"
    sc.add_push(0.5, 0.2, force=(0, 1.0, 0))
    assert sc.vehicle == "imperfect"
    assert sc.reference == dualhex.Line((0.0, 0.0, 1.5), (0.2, 0.0, 1.5), 0.2, 0.5)
    assert sc.attitude is None
    assert sc.pushes == [dualhex.Push(0.5, 0.2, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0))]
    r = dualhex.run(sc)
    assert r.summary["vehicle"] == "imperfect"
    # The line's end reached at 0.7 s (the reference the trace records), and yaw held at 0.
    assert r.trace["ref_x"][-1] == pytest.approx(0.2, abs=1e-12)
    assert np.all(r.trace["ref_yaw_deg"] == 0.0)
    # The same edits saved as a file fly the same (the XML is the scenario).
    copy = tmp_path / "edited.xml"
    sc.set("model", "file", sc.model_path)
    copy.write_text(sc.to_xml())
    again = dualhex.run(str(copy))
    assert np.array_equal(bits(again.trace["y"]), bits(r.trace["y"]))
    # A built scenario.
    hover = dualhex.Scenario.new("hover", dualhex.Setpoint((0, 0, 1)), duration=0.5)
    assert dualhex.run(hover).summary["simulated_time_s"] == pytest.approx(0.5)


def test_bad_paths_name_the_file(tmp_path):
    missing = str(tmp_path / "nope.xml")
    with pytest.raises(FileNotFoundError, match="nope.xml: cannot read scenario file"):
        dualhex.Scenario.load(missing)
    with pytest.raises(FileNotFoundError, match="nope.xml"):
        dualhex.run(missing)
    broken = tmp_path / "broken.xml"
    broken.write_text('<scenario name="x">\n<reference>\n</scenario>')
    with pytest.raises(ValueError, match=r"broken\.xml:\d+: malformed XML"):
        dualhex.run(str(broken))
    with pytest.raises(ValueError, match="vehicle 'heavy' is not allowed; allowed: nominal, imperfect"):
        dualhex.run(os.path.join(SCENARIOS, "yaw_turn.xml"), vehicle="heavy")


def test_mujoco_error_is_a_python_exception(tmp_path):
    """An arena too small for the take-off: mju_error inside mj_step. The runner's handler turns
    it into its message (bad input naming the model), not MuJoCo's default print-and-wait."""
    scene = open(os.path.join(REPO, "models", "scene.xml")).read()
    at = scene.index("<option ")
    (tmp_path / "small_scene.xml").write_text(scene[:at] + '<size memory="2K"/>\n  ' + scene[at:])
    (tmp_path / "dualhex.xml").write_text(open(os.path.join(REPO, "models", "dualhex.xml")).read())
    sc = dualhex.Scenario.new("small", dualhex.Setpoint((0, 0, 1)), duration=1.0,
                              model=str(tmp_path / "small_scene.xml"))
    sc.set("initial", "position", (1.3, 3.5, 0))
    sc.set("initial", "on_ground", True)
    with pytest.raises(ValueError, match=r"small_scene\.xml: the model's memory is too small"):
        dualhex.run(sc, out_dir=tmp_path / "out")
    assert not (tmp_path / "out" / "summary.json").exists()
    assert dualhex.run(os.path.join(SCENARIOS, "yaw_turn.xml")).passed  # the process goes on


def test_gil_is_released_while_simulating():
    """A Python thread counts while run() flies. The switch interval is set far beyond the run,
    so the interpreter never takes the GIL from a thread that holds it: the counter can only
    move during the call if run() released the GIL itself."""
    sc = dualhex.Scenario.load(os.path.join(SCENARIOS, "yaw_turn.xml"))
    sc.duration = 1.0
    counter, stop = [0], threading.Event()

    def count():
        while not stop.wait(0.0005):  # waits without the GIL, counts with it
            counter[0] += 1

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    thread = threading.Thread(target=count)
    try:
        thread.start()
        before = counter[0]
        dualhex.run(sc)
        during = counter[0] - before
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(old)
    assert during > 0
