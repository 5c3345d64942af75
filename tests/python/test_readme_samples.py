"""Every code sample of README.md and plugin/README.md is run, or says why not (issue 24, item 6).

The fenced ```python, ```bash, ```sh and ```cpp blocks of both files are extracted (indented ones too,
inside list items) and each runs in a subprocess with this environment (the project's .venv/
interpreter, PYTHONPATH, DUALHEX_BUILD_DIR, DUALHEX_PLUGIN_LIB of ctest), with a timeout, from a
scratch folder that mirrors the repository root (its top-level entries as symlinks, build/ the
build tree under test), so relative paths (scenarios/, models/, build/plugin/...) resolve and
nothing is written into the checkout. It must exit 0. A C++ block is compiled with g++ against
the MuJoCo of this environment (the wheel's include/ and libmujoco) and run; a block without a
main() is a fragment of one, and is run as the body of main().

A block that is not run here carries, on the line before its fence, one of
  <!-- not-run: REASON -->                  too costly or unsafe here (REASON says what tests it)
  <!-- run-by: PATH (what) -->              PATH runs it (tests/install/wheel_check.py runs the
                                            blocks that need the installed wheel)
and every such marker must sit on a sample: so no sample silently drifts from what is tested.
"""

import os
import re
import subprocess
import sys

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FILES = ("README.md", "plugin/README.md")
LANGS = {"python": "python", "bash": "bash", "sh": "bash", "cpp": "cpp"}
TIMEOUT_S = 60
FENCE = re.compile(r"^(\s*)```(\S*)\s*$")
MARKER = re.compile(r"^\s*<!--\s*(not-run|run-by):\s*(.*?)\s*-->\s*$")


def blocks(relpath):
    """(line of the opening fence, language, code dedented, marker kind or None, marker text)."""
    with open(os.path.join(REPO, relpath)) as f:
        lines = f.read().splitlines()
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, lang, start = m.group(1), m.group(2), i
        i += 1
        body = []
        while i < len(lines) and lines[i].strip() != "```":
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        i += 1
        prev = start - 1
        while prev >= 0 and not lines[prev].strip():
            prev -= 1
        mark = MARKER.match(lines[prev]) if prev >= 0 else None
        out.append((start + 1, lang, "\n".join(body) + "\n", mark.group(1) if mark else None,
                    mark.group(2) if mark else ""))
    return out


def markers(relpath):
    with open(os.path.join(REPO, relpath)) as f:
        return [(n + 1, line) for n, line in enumerate(f.read().splitlines()) if MARKER.match(line)]


SAMPLES = [(path, line, lang, code, kind, why) for path in FILES for line, lang, code, kind, why in blocks(path)
           if lang in LANGS]


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    """A folder that looks like the repository root, with build/ the build tree under test."""
    here = tmp_path_factory.mktemp("readme_root")
    build = os.path.abspath(os.environ.get("DUALHEX_BUILD_DIR") or os.path.join(REPO, "build"))
    for name in os.listdir(REPO):
        if name not in ("build", "out", "dist"):
            os.symlink(os.path.join(REPO, name), here / name)
    os.symlink(build, here / "build")
    return here


def compile_cpp(code, root, name):
    """Builds a C++ sample (a fragment becomes main's body) against this environment's MuJoCo."""
    import glob
    import mujoco
    mj = os.path.dirname(mujoco.__file__)
    lib = sorted(glob.glob(os.path.join(mj, "libmujoco.so.*")))[0]
    if "int main(" not in code:
        includes = "".join(l + "\n" for l in code.splitlines() if l.startswith("#include"))
        body = "".join(l + "\n" for l in code.splitlines() if not l.startswith("#include"))
        code = includes + "#include <mujoco/mujoco.h>\nint main() {\n" + body + "  return 0;\n}\n"
    src, exe = os.path.join(root, "..", name + ".cc"), os.path.join(root, "..", name)
    with open(src, "w") as f:
        f.write(code)
    r = subprocess.run(["g++", "-std=c++17", src, f"-I{mj}/include", lib, f"-Wl,-rpath,{mj}", "-o", exe],
                       capture_output=True, text=True, timeout=TIMEOUT_S)
    assert r.returncode == 0, f"the C++ sample does not compile:\n{code}\n{r.stderr}"
    return exe


@pytest.mark.parametrize("path,line,lang,code,kind,why", SAMPLES,
                         ids=[f"{p}:{n}:{lang}" for p, n, lang, *_ in SAMPLES])
def test_sample(path, line, lang, code, kind, why, root):
    if kind == "not-run":
        assert why, f"{path}:{line}: <!-- not-run: --> without a reason"
        pytest.skip(f"not-run: {why}")
    if kind == "run-by":
        runner = why.split()[0]
        assert os.path.isfile(os.path.join(REPO, runner)), f"{path}:{line}: run-by names no file {runner}"
        with open(os.path.join(REPO, runner)) as f:
            assert "run-by:" in f.read(), f"{path}:{line}: {runner} does not run the run-by samples"
        pytest.skip(f"run by {runner}")
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    if LANGS[lang] == "cpp":
        cmd = [compile_cpp(code, root, f"sample_{line}")]
    elif LANGS[lang] == "python":
        cmd = [sys.executable, "-c", code]
    else:
        cmd = ["bash", "-euo", "pipefail", "-c", code]
    r = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)
    print(f"{path}:{line} ({lang}): exit {r.returncode}\n{r.stdout}{r.stderr}")
    assert r.returncode == 0, f"{path}:{line}: the {lang} sample failed:\n{code}\n{r.stderr}"


@pytest.mark.parametrize("path", FILES)
def test_every_marker_is_on_a_sample(path):
    on_samples = {(line, kind) for p, line, _, _, kind, _ in SAMPLES if p == path and kind}
    marked = blocks(path)
    fences = {ln for ln, *_ in marked}
    for n, text in markers(path):
        # the fence after the marker (blank lines allowed between)
        after = min((ln for ln in fences if ln > n), default=None)
        assert after is not None and any(ln == after and lang in LANGS for ln, lang, *_ in marked), (
            f"{path}:{n}: {text.strip()} is not on a python/bash/sh/cpp sample")
    assert len(on_samples) == len(markers(path))


def test_samples_found():
    langs = {(p, lang) for p, _, lang, *_ in SAMPLES}
    assert ("README.md", "python") in langs and ("plugin/README.md", "python") in langs
    assert sum(1 for s in SAMPLES if s[4] is None) >= 5  # most python samples run here
