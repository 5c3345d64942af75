"""dualhex.run and dualhex.batch: one flight, or many, by the runner of dualhex-sim.

The C++ runner (apps/runner/) flies them with the GIL released, so other Python threads go
on meanwhile. Results are those of `dualhex-sim run` / `dualhex-sim batch` bit for bit: the
summary is the dict summary.json holds, the trace the doubles trace.csv is printed from.
"""

import json
import os
import shutil
import tempfile

from ._native import core
from ._scenario import Scenario


class RunResult:
    """One flight.

    summary   the dict summary.json holds (scenario, pass, status, events, metrics, ...)
    trace     column name of trace.csv -> numpy array of that column (one value per row)
    passed    every expectation held (dualhex-sim run exits 0)
    verdict   the line dualhex-sim run prints
    out_dir   where trace.csv and summary.json were written, or None
    """

    def __init__(self, summary, trace, passed, verdict, out_dir):
        self.summary, self.trace, self.passed, self.verdict, self.out_dir = summary, trace, passed, verdict, out_dir

    @property
    def metrics(self):
        return self.summary["metrics"]

    @property
    def exit_code(self):
        """What dualhex-sim run would exit with: 0 pass, 1 an expectation failed or it diverged."""
        return 0 if self.passed else 1

    def __repr__(self):
        return f"<dualhex.RunResult {self.verdict.splitlines()[0]!r}>"


def _scenario(scenario):
    return scenario if isinstance(scenario, Scenario) else Scenario.load(scenario)


def run(scenario, vehicle=None, out_dir=None):
    """Flies a scenario (a path or a dualhex.Scenario) and returns a RunResult.

    vehicle: "nominal" or "imperfect", as dualhex-sim run --vehicle; None flies the scenario's
    own <vehicle variant> (nominal when it has none). out_dir: also write trace.csv and
    summary.json there, as dualhex-sim run --out does; None writes nothing.
    Bad input raises ValueError (FileNotFoundError for a missing scenario file) with the
    runner's message, naming the file, the field and what is allowed.
    """
    sc = _scenario(scenario)
    out = None if out_dir is None else os.fspath(out_dir)
    summary_json, passed, verdict, columns = core().run(sc._native, vehicle, out)
    trace = dict(zip(core().trace_columns(), columns))
    return RunResult(json.loads(summary_json), trace, passed, verdict, out)


class BatchResult:
    """A batch's table.

    runs       the table: one dict per run, in run-list order, as batch.json's "runs" (index,
               name, scenario, file, vehicle, seed, params, pass, status, metrics, wall_time_s)
    table      the whole batch.json (run_list_id, runs_total, shard, param_names, runs)
    exit_code  as dualhex-sim batch: 0 every run passed, 1 some failed or diverged
    out_dir    where each run's folder, batch.csv and batch.json are, or None (not kept)
    """

    def __init__(self, table, exit_code, out_dir):
        self.table, self.runs, self.exit_code, self.out_dir = table, table["runs"], exit_code, out_dir

    @property
    def passed(self):
        return self.exit_code == 0

    def __repr__(self):
        n = sum(r["pass"] for r in self.runs)
        return f"<dualhex.BatchResult {len(self.runs)} runs, {n} passed>"


def batch(inputs, jobs=2, out_dir=None, vehicle=None, both_vehicles=False, shard=(1, 1), traces=True):
    """Flies scenario files and sweep files (<sweep> root) JOBS at a time in C++ threads, as
    dualhex-sim batch does; returns a BatchResult. Results do not depend on jobs.

    inputs: a path or a list of paths. vehicle: "nominal"/"imperfect" for every plain scenario
    (--vehicle); both_vehicles: each plain scenario on both (--both-vehicles); shard: (I, N),
    the I-th of N slices of the run list (--shard I/N). out_dir: keep every run's trace.csv and
    summary.json there with batch.csv and batch.json; None: a temporary folder, removed.
    traces=False: the runs write summary.json only (--no-trace; a 30 s flight's trace.csv is
    2.8 MB).
    Bad input raises ValueError with the runner's messages. Progress lines go to stderr.
    """
    if isinstance(inputs, (str, os.PathLike)):
        inputs = [inputs]
    inputs = [os.fspath(p) for p in inputs]
    for p in inputs:
        if not os.path.exists(p):
            raise FileNotFoundError(f"{p}: no such scenario or sweep file")
    shard_index, shard_count = shard
    folder = tempfile.mkdtemp(prefix="dualhex-batch.") if out_dir is None else os.fspath(out_dir)
    try:
        rc, error = core().batch(inputs, folder, jobs, shard_index, shard_count, vehicle, both_vehicles, True,
                                 traces)
        table_path = os.path.join(folder, "batch.json")
        table = None
        if os.path.exists(table_path):
            with open(table_path) as f:
                table = json.load(f)
        if rc == 2:
            if table is not None:  # which runs: the table has each one's error
                errors = [f"run {r['name']}: {r['error']}" for r in table["runs"] if r.get("error")]
                error = "; ".join(errors) or error
            raise ValueError(error)
        return BatchResult(table, rc, None if out_dir is None else folder)
    finally:
        if out_dir is None:
            shutil.rmtree(folder, ignore_errors=True)


def gain_fields():
    """The gains set_gain() and <gain> accept: dicts of name, min, max, unit, min_exclusive, integer."""
    return core().gain_fields()


def trace_columns():
    """The column names of trace.csv, in order (RunResult.trace's keys)."""
    return core().trace_columns()
