#!/usr/bin/env bash
# Issue 18: dualhex installed like a library. Installs the (already built) build tree into a
# temporary prefix with `cmake --install`, moves the prefix (nothing may point back into the
# build or source tree but the libmujoco it was built against), then:
#   1. configures and builds tests/install/consumer/, a project outside dualhex that does
#      find_package(dualhex EXACT <VERSION>) and runs its programs: physics_check
#      (dualhex::physics alone, two propulsion constants), allocation_check
#      (dualhex::controller, known allocation answers), hover.c (C: mj_loadPluginLibrary of the
#      installed plugin, the installed scene.xml, 2 s hover within 1 mm), link_plugin
#      (links dualhex::plugin; version.h and the MuJoCo version);
#   2. from a folder outside the repository: the installed dualhex-sim --version (dualhex's
#      VERSION, MuJoCo built against = running, the installed share/dualhex), `check` of every
#      installed scenario (each resolves its model inside the prefix), and `run` of
#      yaw_turn.xml, which passes its expectations.
# Exit 0 when all hold; 1 with the failing step named (its log printed).
#
#   tests/install/install_test.sh BUILD_DIR [CMAKE [C_COMPILER CXX_COMPILER]]
set -uo pipefail

SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fail() {
  echo "install_test: FAIL: $*" >&2
  exit 1
}
(($# == 1 || $# == 2 || $# == 4)) || {
  echo "usage: tests/install/install_test.sh BUILD_DIR [CMAKE [C_COMPILER CXX_COMPILER]]" >&2
  exit 2
}
BUILD="$(cd "$1" && pwd)" || fail "$1: no such build folder"
CMAKE="${2:-cmake}"
compilers=()
(($# == 4)) && compilers=(-DCMAKE_C_COMPILER="$3" -DCMAKE_CXX_COMPILER="$4")
VERSION="$(head -n 1 "$SRC/VERSION")"

T="$(mktemp -d /tmp/dualhex-install.XXXXXX)" || fail "mktemp failed"
trap 'rm -rf "$T"' EXIT
T="$(cd "$T" && pwd -P)"  # no symlink in it: paths below are compared as strings

# step NAME CMD...: runs CMD with its output in $T/NAME.log; on failure prints it and fails.
step() {
  local name="$1"
  shift
  if ! "$@" >"$T/$name.log" 2>&1; then
    cat "$T/$name.log" >&2
    fail "$name: '$*' exited non-zero (output above)"
  fi
}

step install "$CMAKE" --install "$BUILD" --prefix "$T/stage"
mv "$T/stage" "$T/prefix" || fail "mv of the installed prefix failed"
P="$T/prefix"
echo "install_test: installed into a temporary prefix (moved after install)"

for f in bin/dualhex-sim bin/dualhex-render bin/dualhex-efficiency bin/dualhex-bench \
  lib/libdualhex_plugin.so lib/libdualhex_physics.a lib/libdualhex_controller.a \
  include/dualhex/version.h include/dualhex/physics/wind.h include/dualhex/controller/allocation.h include/dualhex/plugin/engine_plugin.h \
  share/dualhex/models/scene.xml share/dualhex/models/dualhex.xml share/dualhex/models/coplanar_scene.xml \
  share/dualhex/scenarios/yaw_turn.xml share/dualhex/scenarios/efficiency/hover.xml \
  share/dualhex/scenarios/sweeps/robustness.xml \
  lib/cmake/dualhex/dualhexConfig.cmake lib/cmake/dualhex/dualhexConfigVersion.cmake; do
  [[ -e "$P/$f" ]] || fail "the install has no $f"
done

# No path back into the build or source tree: the RPATHs, and the package and data files
# (libmujoco's own path, under the source tree's .venv/ by default, is the one allowed).
for bin in "$P"/bin/* "$P/lib/libdualhex_plugin.so"; do
  rpath="$(readelf -d "$bin" | grep -E 'R(UN)?PATH')" || fail "$bin has no RUNPATH"
  [[ "$rpath" != *"$BUILD"* ]] || fail "$bin: RUNPATH points into the build tree: $rpath"
done
leaks="$(grep -rlF -e "$BUILD" "$P/share" "$P/lib/cmake")"
[[ -z "$leaks" ]] || fail "installed files name the build tree: $leaks"
leaks="$(grep -rF "$SRC/" "$P/share" "$P/lib/cmake" | grep -vF "$SRC/.venv/")"
[[ -z "$leaks" ]] || fail "installed files name the source tree: $leaks"
plugin_dep="$(ldd "$P/bin/dualhex-sim" | sed -n 's/^[[:space:]]*libdualhex_plugin\.so => \(.*\) (0x.*$/\1/p')"
[[ -n "$plugin_dep" && "$(realpath "$plugin_dep")" == "$P/lib/libdualhex_plugin.so" ]] ||
  fail "the installed dualhex-sim does not load the installed plugin but '$plugin_dep'"

# 1. The outside project.
step consumer_configure "$CMAKE" -S "$SRC/tests/install/consumer" -B "$T/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$P" -DDUALHEX_EXPECTED_VERSION="$VERSION" "${compilers[@]}"
step consumer_build "$CMAKE" --build "$T/consumer" -j 2
for prog in physics_check allocation_check hover link_plugin; do
  step "$prog" "$T/consumer/$prog"
  cat "$T/$prog.log"
done

# 2. The installed executable, from a folder outside the repository.
mkdir -p "$T/elsewhere" || fail "mkdir $T/elsewhere failed"
cd "$T/elsewhere" || fail "cd to a folder outside the repository failed"
step version "$P/bin/dualhex-sim" --version
mapfile -t v <"$T/version.log"
cat "$T/version.log"
[[ "${v[0]:-}" == "dualhex $VERSION" ]] || fail "--version line 1 is '${v[0]:-}', expected 'dualhex $VERSION'"
[[ "${v[1]:-}" =~ ^MuJoCo\ ([0-9.]+)\ \(built\ against\),\ ([0-9.]+)\ \(running\)$ ]] ||
  fail "--version line 2 is '${v[1]:-}', expected 'MuJoCo X (built against), X (running)'"
[[ "${BASH_REMATCH[1]}" == "${BASH_REMATCH[2]}" ]] || fail "built against MuJoCo ${BASH_REMATCH[1]}, running ${BASH_REMATCH[2]}"
[[ "${v[2]:-}" == "models and scenarios: $P/share/dualhex" ]] ||
  fail "--version line 3 is '${v[2]:-}', expected the installed $P/share/dualhex"

step check "$P/bin/dualhex-sim" check "$P"/share/dualhex/scenarios/*.xml "$P"/share/dualhex/scenarios/efficiency/*.xml
outside="$(grep -v "model $P/share/dualhex/models/" "$T/check.log")"
[[ -z "$outside" ]] || fail "installed scenarios resolve models outside the prefix: $outside"
echo "install_test: dualhex-sim check: $(wc -l <"$T/check.log") installed scenarios, every model in the prefix"

step run "$P/bin/dualhex-sim" run "$P/share/dualhex/scenarios/yaw_turn.xml" --out yaw --quiet
cat "$T/run.log"
grep -qF "\"file\": \"$P/share/dualhex/scenarios/yaw_turn.xml\"" yaw/summary.json ||
  fail "yaw/summary.json does not name the installed scenarios/yaw_turn.xml"
[[ -s yaw/trace.csv ]] || fail "dualhex-sim run wrote no yaw/trace.csv"

echo "install_test: all checks passed"
