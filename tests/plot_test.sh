#!/usr/bin/env bash
# The plot scripts on real outputs: flies a 2 s hover and a 3-run sweep with dualhex-sim,
# runs scripts/plot_run.py and scripts/plot_batch.py, and checks that every expected PNG
# exists, is non-empty and has the expected size in pixels (from the PNG header; the
# pixels themselves are not compared). Also checks that bad inputs exit 2 naming the
# file or column.
#
#   tests/plot_test.sh PATH/TO/dualhex-sim
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY="$(dirname "$0")/../.venv/bin/python"
fail() {
  echo "plot_test: FAIL: $*" >&2
  exit 1
}
(($# == 1)) || {
  echo "usage: tests/plot_test.sh PATH/TO/dualhex-sim" >&2
  exit 2
}
SIM="$1"
[[ -x "$SIM" ]] || fail "$SIM: not an executable"
"$PY" -c 'import matplotlib, numpy' 2>/dev/null || fail "$PY lacks matplotlib/numpy (scripts/setup.sh installs them into .venv/)"

T="$(mktemp -d /tmp/dualhex-plot.XXXXXX)" || fail "mktemp failed"
trap 'rm -rf "$T"' EXIT

cat >"$T/hover.xml" <<EOF
<scenario name="plot_hover" description="2 s hover with a small push, for the plot test.">
  <model file="$ROOT/models/scene.xml"/>
  <simulation duration="2" trace_rate="100"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
  <push start="0.5" duration="0.2" force="0.5 0 0"/>
  <expect metric="position_rms_m" max="0.5"/>
</scenario>
EOF
cat >"$T/sweep.xml" <<'EOF'
<sweep name="plot_mass" scenario="hover.xml" mode="grid">
  <param name="vehicle.mass_scale" values="0.9 1.0 1.1"/>
</sweep>
EOF

# check_png FILE WIDTH HEIGHT
check_png() {
  [[ -s "$1" ]] || fail "$1: missing or empty"
  local size
  size="$("$PY" -c '
import struct, sys
with open(sys.argv[1], "rb") as f:
    head = f.read(24)
if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
    sys.exit("not a PNG file")
print("%dx%d" % struct.unpack(">II", head[16:24]))' "$1")" || fail "$1: not a PNG"
  [[ "$size" == "$2x$3" ]] || fail "$1: $size pixels, expected $2x$3"
  echo "plot_test: ok $(basename "$1") $size"
}

"$SIM" run "$T/hover.xml" --out "$T/run" --quiet >"$T/run.log" 2>&1 || fail "dualhex-sim run: $(cat "$T/run.log")"
"$PY" "$ROOT/scripts/plot_run.py" "$T/run" >"$T/plot_run.log" 2>&1 || fail "plot_run.py: $(cat "$T/plot_run.log")"
# figsize (inches) x 110 dpi, as in plot_run.py.
check_png "$T/run/trajectory.png" 1320 605
check_png "$T/run/position.png" 1100 990
check_png "$T/run/attitude.png" 1100 825
check_png "$T/run/frames.png" 1320 770
check_png "$T/run/rotors.png" 1100 770

"$SIM" batch "$T/sweep.xml" --out "$T/batch" -j 2 --quiet >"$T/batch.log" 2>&1 || fail "dualhex-sim batch: $(cat "$T/batch.log")"
"$PY" "$ROOT/scripts/plot_batch.py" "$T/batch" >"$T/plot_batch.log" 2>&1 || fail "plot_batch.py: $(cat "$T/plot_batch.log")"
# One swept parameter: 1320 x 110 * (4 + 3.6).
check_png "$T/batch/batch_summary.png" 1320 836
"$PY" "$ROOT/scripts/plot_batch.py" "$T/batch" --metric max_frame_tilt_deg --out "$T/tilt.png" >/dev/null 2>&1 ||
  fail "plot_batch.py --metric max_frame_tilt_deg failed"
check_png "$T/tilt.png" 1320 836

# Bad inputs: exit 2, the message names the file or the column.
expect_error() { # WHAT PATTERN COMMAND...
  local what="$1" pattern="$2" rc=0 msg
  shift 2
  msg="$("$@" 2>&1 >/dev/null)" || rc=$?
  ((rc == 2)) || fail "$what: exit $rc, expected 2 ($msg)"
  grep -qF -- "$pattern" <<<"$msg" || fail "$what: message '$msg' does not name '$pattern'"
  echo "plot_test: ok $what -> $msg"
}
mkdir -p "$T/empty"
expect_error "plot_batch.py without batch.csv" "$T/empty/batch.csv" "$PY" "$ROOT/scripts/plot_batch.py" "$T/empty"
expect_error "plot_batch.py --metric unknown" "'no_such_metric'" \
  "$PY" "$ROOT/scripts/plot_batch.py" "$T/batch" --metric no_such_metric
sed '1s/,pass,/,passed,/' "$T/batch/batch.csv" >"$T/empty/batch.csv"
expect_error "plot_batch.py without column pass" "column 'pass'" "$PY" "$ROOT/scripts/plot_batch.py" "$T/empty"
expect_error "plot_run.py without trace.csv" "$T/empty/trace.csv" "$PY" "$ROOT/scripts/plot_run.py" "$T/empty"
[[ ! -e "$T/empty/batch_summary.png" ]] || fail "plot_batch.py wrote a figure from a bad input"
echo "plot_test: PASS"
