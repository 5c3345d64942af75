#!/usr/bin/env bash
# The main job: set everything up, fly the paper's circle (scenarios/paper_circle.xml) and
# write its trace, summary, plots and video to OUT_DIR (default out/paper_circle).
#   scripts/fly_paper_circle.sh [OUT_DIR] [--no-video]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="out/paper_circle"
VIDEO=1
for arg in "$@"; do
  case "$arg" in
    --no-video) VIDEO=0 ;;
    -h|--help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fly_paper_circle.sh: unknown option '$arg' (allowed: --no-video, --help)" >&2; exit 2 ;;
    *) OUT="$arg" ;;
  esac
done
cd "$ROOT"
scripts/setup.sh
echo "dualhex: flying scenarios/paper_circle.xml -> $OUT/"
status=0
build/apps/dualhex-sim run scenarios/paper_circle.xml --out "$OUT" || status=$?
if [[ $status -eq 2 ]]; then exit 2; fi
.venv/bin/python scripts/plot_run.py "$OUT"
if [[ $VIDEO -eq 1 ]]; then
  build/apps/dualhex-render scenarios/paper_circle.xml -o "$OUT/flight.mp4"
fi
echo "dualhex: outputs in $OUT/:"
ls -1 "$OUT" | sed 's/^/  /'
exit $status
