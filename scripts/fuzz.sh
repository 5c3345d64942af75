#!/usr/bin/env bash
# Build the scenario parser's libFuzzer target (tests/fuzz/scenario_fuzzer.cc) with clang and
# AddressSanitizer + UndefinedBehaviorSanitizer, and fuzz it for SECONDS (default 60).
#
#   scripts/fuzz.sh [SECONDS]
#
# Seeds: scenarios/*.xml and tests/bad_inputs/scenarios/*.xml; dictionary tests/fuzz/scenario.dict.
# The corpus grows in build-fuzz/corpus/ (kept between runs); a crashing, leaking or
# UB-triggering input is written to build-fuzz/findings/ and the script fails. Reproduce one
# with  build-fuzz/scenario_fuzzer build-fuzz/findings/crash-...
#
# Installs clang and libclang-rt-14-dev from Debian when they are missing (as root).
# Exit status: 0 no finding, 1 a finding or a build error, 77 skipped (no clang with
# libFuzzer and none installable).
# Environment: FUZZ_BUILD_DIR (default build-fuzz/), FUZZ_ARGS (extra libFuzzer options),
# DUALHEX_DETECT_LEAKS 1 or 0 (default: on when LeakSanitizer works here).
set -euo pipefail

# shellcheck source=scripts/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ROOT="$DUALHEX_ROOT"

case "${1:-}" in
  -h | --help)
    sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
esac
seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  dualhex_die fuzz "SECONDS must be a positive whole number, not '$seconds'"
fi
(($# <= 1)) || dualhex_die fuzz "usage: scripts/fuzz.sh [SECONDS]"

skip() {
  dualhex_log fuzz "SKIP: $*"
  exit 77
}

build_dir="$(dualhex_abs_dir "${FUZZ_BUILD_DIR:-build-fuzz}")"
mkdir -p "$build_dir"

# --- clang with libFuzzer ------------------------------------------------------------
probe() {
  local cxx
  for cxx in clang++ clang++-14; do
    command -v "$cxx" >/dev/null 2>&1 || continue
    printf 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }\n' >"$build_dir/probe.cc"
    if "$cxx" -fsanitize=fuzzer,address,undefined "$build_dir/probe.cc" -o "$build_dir/probe" >/dev/null 2>&1; then
      CXX_FUZZ="$cxx"
      return 0
    fi
  done
  return 1
}
PACKAGES=(clang libclang-rt-14-dev)
if ! probe; then
  [[ "$(id -u)" -eq 0 ]] || skip "no clang++ with -fsanitize=fuzzer, and not root to install ${PACKAGES[*]}"
  command -v apt-get >/dev/null 2>&1 || skip "no clang++ with -fsanitize=fuzzer and no apt-get"
  dualhex_log fuzz "installing ${PACKAGES[*]}"
  log="$build_dir/apt.log"
  apt_install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" >"$log" 2>&1; }
  if ! apt_install; then
    { apt-get update -q >"$log" 2>&1 && apt_install; } || skip "apt-get install ${PACKAGES[*]} failed: $(tail -n 3 "$log" | tr '\n' ' ')"
  fi
  probe || skip "installed ${PACKAGES[*]} but clang++ -fsanitize=fuzzer still does not link"
fi
# MuJoCo from the project environment (scripts/setup.sh), Eigen and tinyxml2 from Debian.
MJ_DIR="$("$ROOT/.venv/bin/python" -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))' 2>/dev/null)" ||
  dualhex_die fuzz ".venv/ has no mujoco: run scripts/setup.sh first"
MJ_LIB="$(ls "$MJ_DIR"/libmujoco.so.*.*.* 2>/dev/null | head -n 1)"
for h in "$MJ_DIR/include/mujoco/mujoco.h" "$MJ_LIB" /usr/include/eigen3/Eigen/Core /usr/include/tinyxml2.h; do
  [[ -n "$h" && -f "$h" ]] || dualhex_die fuzz "${h:-libmujoco.so} missing: run scripts/setup.sh first"
done

# --- build ---------------------------------------------------------------------------
# The parser and what it calls: xml_reader, the sensor and imperfection defaults and checks
# (plugin; sensors.cc links MuJoCo), the controller's settings and the plant models they use
# (physics/).
SOURCES=(
  tests/fuzz/scenario_fuzzer.cc
  apps/runner/scenario.cc
  apps/runner/xml_reader.cc
  apps/runner/metric_names.cc
  plugin/src/sensors.cc
  plugin/src/imu_vibration.cc
  plugin/src/imperfections.cc
  plugin/src/vehicle_model.cc
  plugin/src/sensor_fields.cc
  plugin/src/rotor_set.cc
  plugin/src/body_wrenches.cc
  plugin/src/rotor_model.cc
  plugin/src/plugin_config.cc
  plugin/src/instance_names.cc
  controller/src/geometry.cc
  physics/src/propulsion.cc
  physics/src/propulsion_data.cc
  physics/src/random.cc
  controller/src/digital_filter.cc
  controller/src/settings_fields.cc
)
# shellcheck disable=SC2054 # the commas belong to -fsanitize=
FLAGS=(-std=c++17 -g -O1 -fno-omit-frame-pointer -ffp-contract=off
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
  "-DDUALHEX_SOURCE_DIR=\"$ROOT\""
  -I"$ROOT/apps" -I"$ROOT/plugin/include" -I"$ROOT/controller/include" -I"$ROOT/physics/include" -I/usr/include/eigen3 -I"$MJ_DIR/include")
bin="$build_dir/scenario_fuzzer"
objs=()
dualhex_log fuzz "building $(dualhex_pretty_dir "$build_dir")scenario_fuzzer with $CXX_FUZZ"
for src in "${SOURCES[@]}"; do
  obj="$build_dir/obj/${src//\//_}.o"
  objs+=("$obj")
  # Rebuild when the source or any header it included (-MMD) is newer than the object.
  if [[ -f "$obj" && -f "$obj.d" ]]; then
    stale=0
    # shellcheck disable=SC2013 # make-style dependency lists: words, not lines
    for dep in $(sed -e 's/^[^:]*://' -e 's/\\$//' "$obj.d"); do
      [[ "$dep" -nt "$obj" ]] && { stale=1; break; }
    done
    ((stale)) || continue
  fi
  mkdir -p "$build_dir/obj"
  if [[ "$src" == tests/fuzz/* ]]; then
    "$CXX_FUZZ" "${FLAGS[@]}" -MMD -MF "$obj.d" -c "$ROOT/$src" -o "$obj"
  else  # -fsanitize=fuzzer-no-link: instrumented for coverage, no second main
    "$CXX_FUZZ" "${FLAGS[@]/-fsanitize=fuzzer,address,undefined/-fsanitize=fuzzer-no-link,address,undefined}" \
      -MMD -MF "$obj.d" -c "$ROOT/$src" -o "$obj"
  fi
done
"$CXX_FUZZ" "${FLAGS[@]}" "${objs[@]}" -o "$bin" "$MJ_LIB" -Wl,-rpath,"$MJ_DIR" -ltinyxml2

# --- seeds and run -------------------------------------------------------------------
seeds="$build_dir/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$build_dir/corpus" "$build_dir/findings"
cp "$ROOT"/scenarios/*.xml "$ROOT"/tests/bad_inputs/scenarios/*.xml "$seeds/"

detect_leaks="${DUALHEX_DETECT_LEAKS:-}"
if [[ -z "$detect_leaks" ]]; then
  if CXX="$CXX_FUZZ" dualhex_lsan_works "$build_dir/lsan-probe"; then detect_leaks=1; else
    detect_leaks=0
    dualhex_log fuzz "LeakSanitizer does not work here; fuzzing with detect_leaks=0"
  fi
fi
export ASAN_OPTIONS="detect_leaks=$detect_leaks${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

dualhex_log fuzz "fuzzing for ${seconds}s (corpus $(dualhex_pretty_dir "$build_dir/corpus"), findings $(dualhex_pretty_dir "$build_dir/findings"))"
rc=0
# shellcheck disable=SC2086 # FUZZ_ARGS is a list of options
"$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
  -detect_leaks="$detect_leaks" -print_final_stats=1 \
  -dict="$ROOT/tests/fuzz/scenario.dict" -artifact_prefix="$build_dir/findings/" \
  ${FUZZ_ARGS:-} "$build_dir/corpus" "$seeds" || rc=$?
if ((rc != 0)); then
  dualhex_log fuzz "FAILED: the fuzzer found a problem (exit code $rc); inputs in $(dualhex_pretty_dir "$build_dir/findings")"
  exit 1
fi
dualhex_log fuzz "no finding in ${seconds}s"
