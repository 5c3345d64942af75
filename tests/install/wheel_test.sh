#!/usr/bin/env bash
# Issue 18: dualhex installed like a library, from Python. Builds the wheel of this checkout
# (pyproject.toml: scikit-build-core; only dualhex._core and what it links), checks what it
# holds, installs it into a fresh temporary virtual environment with `pip install WHEEL` (which
# brings its MuJoCo, mujoco-core==the version it was built against), then from a folder outside
# the repository runs tests/install/wheel_check.py in that environment: `import dualhex, mujoco`,
# the installed scene with the plugin `import dualhex` loaded, a 2 s hover within 1 mm after a
# 3 s settle, and dualhex.run of an installed scenario (equal to DUALHEX_SIM's run bit for bit);
# a script with only `import mujoco` (the wheel's entry point), the README samples that need the
# wheel, and `python -m mujoco.viewer --mjcf=<installed scene.xml>` under Xvfb.
# Exit 0 when all hold; 1 with the failing step named (its log printed).
#
#   tests/install/wheel_test.sh BUILD_DIR PYTHON DUALHEX_SIM
#
# PYTHON: an interpreter whose environment has the build requirements of pyproject.toml
# (.venv/bin/python: scripts/requirements.txt pins scikit-build-core, nanobind, mujoco-core).
# The wheel is built with --no-build-isolation from it (nothing downloaded, and the CMake build
# folder BUILD_DIR/python_wheel/ is kept, so a second run only relinks what changed). The new
# environment gets mujoco-core and numpy from PyPI, constrained to scripts/requirements.txt's
# pins: the versions the project tests, which pip's cache holds after scripts/setup.sh.
set -uo pipefail

SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fail() {
  echo "wheel_test: FAIL: $*" >&2
  exit 1
}
(($# == 3)) || {
  echo "usage: tests/install/wheel_test.sh BUILD_DIR PYTHON DUALHEX_SIM" >&2
  exit 2
}
BUILD="$(cd "$1" && pwd)" || fail "$1: no such build folder"
PY="$2"
SIM="$3"
VERSION="$(head -n 1 "$SRC/VERSION")"
"$PY" -c 'import scikit_build_core, nanobind, mujoco' 2>/dev/null ||
  fail "$PY lacks scikit-build-core, nanobind or mujoco (pip install -r scripts/requirements.txt; scripts/setup.sh does)"

T="$(mktemp -d /tmp/dualhex-wheel.XXXXXX)" || fail "mktemp failed"
trap 'rm -rf "$T"' EXIT
T="$(cd "$T" && pwd -P)"

# step NAME CMD...: runs CMD with its output in $T/NAME.log; on failure prints it and fails.
# Prints how long it took (for the record; nothing is asserted on time).
step() {
  local name="$1" start=$SECONDS
  shift
  if ! "$@" >"$T/$name.log" 2>&1; then
    cat "$T/$name.log" >&2
    fail "$name: '$*' exited non-zero (output above)"
  fi
  echo "wheel_test: $name: $((SECONDS - start)) s"
}

# 1. The wheel. Two parallel jobs: ctest reserves two processors for this test.
step wheel env CMAKE_BUILD_PARALLEL_LEVEL=2 "$PY" -m pip wheel "$SRC" --no-deps --no-build-isolation \
  --disable-pip-version-check -w "$T/dist" --config-settings=build-dir="$BUILD/python_wheel"
wheels=("$T"/dist/dualhex-"$VERSION"-*.whl)
if ((${#wheels[@]} != 1)) || [[ ! -f "${wheels[0]}" ]]; then
  fail "pip wheel made no single dist/dualhex-$VERSION-*.whl"
fi
WHEEL="${wheels[0]}"
echo "wheel_test: built $(basename "$WHEEL") ($(($(stat -c %s "$WHEEL") / 1024)) KiB)"

# What it holds: the bindings, the plugin, the versions, the models and scenarios; not the build
# tree's _build_config.py (paths into the build tree), bytecode, or the fuzzer's scratch input.
"$PY" - "$WHEEL" <<'EOF' || fail "the wheel's contents (above)"
import fnmatch, sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
need = ["dualhex/__init__.py", "dualhex/_core.*.so", "dualhex/_version.py", "dualhex/lib/libdualhex_plugin.so",
        "dualhex/share/models/scene.xml", "dualhex/share/models/dualhex.xml", "dualhex/share/scenarios/yaw_turn.xml",
        "dualhex/share/scenarios/sweeps/robustness.xml", "dualhex/envs/hover.py"]
bad = [p for p in need if not fnmatch.filter(names, p)]
bad += [f"unwanted {n}" for n in names if n.endswith((".pyc", "_build_config.py", "fuzz_input.xml"))]
for b in bad:
    print(f"wheel_test: the wheel: {b}" if b.startswith("unwanted") else f"wheel_test: the wheel has no {b}")
sys.exit(1 if bad else 0)
EOF

# 2. A fresh environment with the wheel and its MuJoCo.
step venv "$PY" -m venv "$T/venv"
# glfw: what `python -m mujoco.viewer` imports (wheel_check.py opens the installed scene in it).
step pip_install "$T/venv/bin/python" -m pip install --disable-pip-version-check "$WHEEL" glfw \
  -c "$SRC/scripts/requirements.txt"
SITE="$("$T/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_path("platlib"))')"
PKG="$SITE/dualhex"
# The binaries find libmujoco (and _core the plugin) relative to themselves, inside site-packages.
for lib in "$PKG/lib/libdualhex_plugin.so" "$PKG"/_core.*.so; do
  # shellcheck disable=SC2016 # a literal $ORIGIN
  readelf -d "$lib" | grep -q 'RUNPATH.*\[\$ORIGIN' || fail "$lib has no \$ORIGIN-relative RUNPATH"
  mj="$(ldd "$lib" | sed -n 's/^[[:space:]]*libmujoco\.so\.[0-9.]* => \(.*\) (0x.*$/\1/p')"
  [[ -n "$mj" && "$(realpath "$mj")" == "$(realpath "$SITE/mujoco")"/libmujoco.so.* ]] ||
    fail "$lib does not find the mujoco-core package's libmujoco but '$mj'"
done
plugin="$(ldd "$PKG"/_core.*.so | sed -n 's/^[[:space:]]*libdualhex_plugin\.so => \(.*\) (0x.*$/\1/p')"
[[ -n "$plugin" && "$(realpath "$plugin")" == "$PKG/lib/libdualhex_plugin.so" ]] ||
  fail "_core does not find the bundled plugin but '$plugin'"
leaks="$(grep -rlF -e "$BUILD" -e "$SRC/" "$PKG" --include='*.py' --include='*.xml')"
[[ -z "$leaks" ]] || fail "installed files name the build or source tree: $leaks"
echo "wheel_test: installed into a fresh virtual environment ($(readelf -d "$PKG/lib/libdualhex_plugin.so" |
  sed -n 's/.*RUNPATH.*\[\(.*\)\]/plugin RUNPATH \1/p'))"

# 3. From outside the repository, nothing of the checkout in sight: -I (no PYTHON* variables,
# no script folder on the path) and no DUALHEX_* variable that would point back into it.
mkdir -p "$T/elsewhere" || fail "mkdir $T/elsewhere failed"
cd "$T/elsewhere" || fail "cd to a folder outside the repository failed"
step check env -u DUALHEX_BUILD_DIR -u DUALHEX_PLUGIN_LIB -u DUALHEX_MODELS_DIR -u DUALHEX_SCENARIOS_DIR \
  "$T/venv/bin/python" -I "$SRC/tests/install/wheel_check.py" "$VERSION" "$SIM" "$SRC"
cat "$T/check.log"
echo "wheel_test: all checks passed"
