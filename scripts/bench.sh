#!/usr/bin/env bash
# Benchmarks (issue 7): builds Release (scripts/setup.sh), runs dualhex-bench (Google
# Benchmark, every case in one process, repeated and randomly interleaved), the Monte Carlo
# batch (bench/monte_carlo_1000.xml, dualhex-sim batch -j 2), the memory runs
# (/usr/bin/time -v) and the timestep study, and writes bench/results.json and
# bench/results.md. bench/README.md explains every case and figure.
#
#   scripts/bench.sh [--skip-build] [--quick] [--no-profile]
#
#   --skip-build   use the binaries already in BUILD_DIR (no setup.sh)
#   --quick        1 repetition instead of 3, and a 100-run Monte Carlo (scaled to 1000)
#   --no-profile   skip the callgrind profile (instructions per step by component, issue 17;
#                  about 4 minutes; needs valgrind)
#
# Environment: BUILD_DIR (default build/), REPETITIONS (3), MC_SAMPLES (1000),
# MC_JOBS (2), OUT_DIR (default bench/).
set -euo pipefail

# shellcheck source=scripts/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ROOT="$DUALHEX_ROOT"
COMMAND="scripts/bench.sh $*"

skip_build=0
profile=1
REPETITIONS="${REPETITIONS:-3}"
MC_SAMPLES="${MC_SAMPLES:-1000}"
MC_JOBS="${MC_JOBS:-2}"
for arg in "$@"; do
  case "$arg" in
    --skip-build) skip_build=1 ;;
    --no-profile) profile=0 ;;
    --quick)
      REPETITIONS=1
      MC_SAMPLES=100
      ;;
    -h | --help)
      sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *) dualhex_die bench "unknown option $arg (see --help)" ;;
  esac
done

BUILD_DIR="$(dualhex_abs_dir "${BUILD_DIR:-build}")"
OUT_DIR="$(dualhex_abs_dir "${OUT_DIR:-bench}")"
if ((skip_build == 0)); then
  BUILD_DIR="$BUILD_DIR" BUILD_TYPE=Release "$ROOT/scripts/setup.sh"
fi
BENCH="$BUILD_DIR/apps/bench/dualhex-bench"
SIM="$BUILD_DIR/apps/dualhex-sim"
for exe in "$BENCH" "$SIM"; do
  [[ -x "$exe" ]] || dualhex_die bench "$exe not built (run without --skip-build)"
done
[[ -x /usr/bin/time ]] || dualhex_die bench "/usr/bin/time missing (apt-get install time)"
build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")"
[[ "$build_type" == Release ]] || dualhex_log bench "warning: $BUILD_DIR is a '$build_type' build, not Release"

WORK="$(mktemp -d "${TMPDIR:-/tmp}/dualhex-bench.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$OUT_DIR"

loadavg() { cut -d' ' -f1-3 /proc/loadavg; }
load_start="$(loadavg)"
dualhex_log bench "load average at start: $load_start ($(nproc) cores); work dir $WORK"

# --- 1. dualhex-bench --------------------------------------------------------------
dualhex_log bench "dualhex-bench: $REPETITIONS repetitions, random interleaving (a few minutes)"
"$BENCH" --benchmark_repetitions="$REPETITIONS" --benchmark_enable_random_interleaving=true \
  --benchmark_report_aggregates_only=true --benchmark_out="$WORK/gbench.json" --benchmark_out_format=json \
  2>"$WORK/bench.stderr" | tee "$WORK/gbench.txt"

# --- 2. Monte Carlo ---------------------------------------------------------------
mc_sweep="$ROOT/bench/monte_carlo_1000.xml"
if [[ "$MC_SAMPLES" != 1000 ]]; then
  sed "s/samples=\"1000\"/samples=\"$MC_SAMPLES\"/; s#\"\.\./scenarios/#\"$ROOT/scenarios/#" "$mc_sweep" >"$WORK/mc.xml"
  mc_sweep="$WORK/mc.xml"
fi
# --no-trace: summaries only, as a user keeps a 1000-run sweep (its traces would be 2.8 GB).
dualhex_log bench "Monte Carlo: $MC_SAMPLES paper circles, dualhex-sim batch -j $MC_JOBS --no-trace"
/usr/bin/time -v -o "$WORK/time_mc.txt" "$SIM" batch "$mc_sweep" -j "$MC_JOBS" --no-trace --out "$WORK/mc" -q \
  2>"$WORK/mc.stderr" || true
cp "$WORK/mc/batch.json" "$WORK/mc_batch.json" 2>/dev/null || true
rm -rf "$WORK/mc"
grep -E "Elapsed|Maximum resident" "$WORK/time_mc.txt" >&2 || true

# --- 3. Memory: a paper circle, a 10x longer one, a 16-run batch ------------------
dualhex_log bench "memory: paper circle 30 s and 300 s, 16-run batch"
sed "s#file=\"\.\./models/#file=\"$ROOT/models/#" "$ROOT/scenarios/paper_circle.xml" >"$WORK/pc30.xml"
sed 's/duration="30"/duration="300"/; s/name="paper_circle"/name="paper_circle_300s"/' "$WORK/pc30.xml" >"$WORK/pc300.xml"
/usr/bin/time -v -o "$WORK/time_run30.txt" "$SIM" run "$WORK/pc30.xml" --out "$WORK/run30" >/dev/null || true
/usr/bin/time -v -o "$WORK/time_run300.txt" "$SIM" run "$WORK/pc300.xml" --out "$WORK/run300" >/dev/null || true
ls -l "$WORK/run30/trace.csv" "$WORK/run300/trace.csv" >&2 || true
rm -rf "$WORK/run30" "$WORK/run300"
sed "s/samples=\"1000\"/samples=\"16\"/; s#\"\.\./scenarios/#\"$ROOT/scenarios/#" "$ROOT/bench/monte_carlo_1000.xml" >"$WORK/b16.xml"
/usr/bin/time -v -o "$WORK/time_batch16.txt" "$SIM" batch "$WORK/b16.xml" -j 2 --out "$WORK/b16" -q \
  2>/dev/null || true
rm -rf "$WORK/b16"

# --- 4. Timestep study ------------------------------------------------------------
dualhex_log bench "timestep study: dt = 0.25, 0.5, 1, 2 ms"
"$ROOT/.venv/bin/python" "$ROOT/scripts/timestep_study.py" --sim "$SIM" --out "$WORK/timestep" --json "$WORK/timestep.json"
rm -rf "$WORK/timestep"

# --- 5. Profile: instructions per step by component (bench/profile.md) -------------
# Instruction counts do not depend on the machine's load: the budget that explains the times.
if ((profile == 1)) && command -v valgrind >/dev/null 2>&1; then
  dualhex_log bench "profile: callgrind of the paper circle and of the bare / closed-loop steps (a few minutes)"
  cg() { valgrind --tool=callgrind --callgrind-out-file="$WORK/cg_$1.out" "${@:2}" >"$WORK/cg_$1.log" 2>&1 || true; }
  cg paper_circle "$SIM" run "$WORK/pc30.xml" --out "$WORK/cg_run"
  cg bare "$BENCH" '--benchmark_filter=^BM_BareStep/ground:0$' --benchmark_min_time=0.05
  cg closed_loop "$BENCH" '--benchmark_filter=^BM_ClosedLoop/ground:0/sensors:0$' --benchmark_min_time=0.05
  cg sensors "$BENCH" '--benchmark_filter=^BM_ClosedLoop/ground:0/sensors:1$' --benchmark_min_time=0.05
  rm -rf "$WORK/cg_run"
  budget="$ROOT/.venv/bin/python $ROOT/bench/profile_budget.py"
  $budget "$WORK/cg_paper_circle.out" --label "paper circle, \`dualhex-sim run\` (30 s)" \
    --json "$WORK/profile_paper_circle.json" >"$WORK/profile_paper_circle.md" || true
  $budget "$WORK/cg_bare.out" --per '^mj_step$' --mujoco-only --label "bare \`mj_step\` (BM_BareStep/ground:0)" \
    --json "$WORK/profile_bare.json" >"$WORK/profile_bare.md" || true
  $budget "$WORK/cg_closed_loop.out" --label "closed loop, hover (BM_ClosedLoop/ground:0/sensors:0)" \
    --json "$WORK/profile_closed_loop.json" >"$WORK/profile_closed_loop.md" || true
  $budget "$WORK/cg_sensors.out" --label "closed loop + sensors and estimator (BM_ClosedLoop/ground:0/sensors:1)" \
    --json "$WORK/profile_sensors.json" >"$WORK/profile_sensors.md" || true
else
  dualhex_log bench "profile skipped (--no-profile, or no valgrind)"
fi

# --- 6. Report --------------------------------------------------------------------
load_end="$(loadavg)"
cpu_model="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
# The MuJoCo the build uses: the wheel in .venv (not Debian's package, which may be installed too).
mujoco="$("$ROOT/.venv/bin/python" -c 'import mujoco; print(mujoco.__version__)' 2>/dev/null || echo unknown)"
commit="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [[ -n "$(git -C "$ROOT" status --porcelain 2>/dev/null)" ]]; then commit="$commit+dirty"; fi
cat >"$WORK/machine.json" <<EOF
{"nproc": $(nproc), "cpu_model": "$cpu_model", "load_start": "$load_start", "load_end": "$load_end",
 "mujoco": "$mujoco", "build_type": "$build_type", "commit": "$commit",
 "date": "$(date -u +%Y-%m-%dT%H:%MZ)", "command": "$COMMAND",
 "repetitions": $REPETITIONS, "monte_carlo_samples": $MC_SAMPLES}
EOF
"$ROOT/.venv/bin/python" "$ROOT/scripts/bench_report.py" --dir "$WORK" --json "$OUT_DIR/results.json" --md "$OUT_DIR/results.md"
cp "$WORK/gbench.json" "$OUT_DIR/gbench.json"
dualhex_log bench "wrote $(dualhex_pretty_dir "$OUT_DIR")results.json, results.md, gbench.json (load at end: $load_end)"
cat "$OUT_DIR/results.md"
