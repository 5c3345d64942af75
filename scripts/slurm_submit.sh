#!/usr/bin/env bash
# Submit a dualhex batch (scenarios and sweeps) to Slurm: a job array with one shard
# per array task, then a merge job that runs only when every shard succeeded.
#
#   scripts/slurm_submit.sh --shards N --out DIR [options] INPUT.xml...
#
# Options:
#   --shards N          number of shards = array tasks 1..N (required)
#   --out DIR           output directory on a file system every node sees (required)
#   --jobs J            runs at a time inside each shard (threads; default 1); each
#                       array task asks for J CPUs (--cpus-per-task=J)
#   --partition P       Slurm partition (default: the cluster's default)
#   --time T            time limit of each shard, Slurm syntax (e.g. 30, 1:00:00)
#   --dualhex-sim PATH  the simulator (default: build/apps/dualhex-sim of this
#                       repository, else dualhex-sim on PATH)
#   -h, --help          print this help
#
# Array task I runs
#   dualhex-sim batch INPUT... --out DIR/shard_I -j J --shard I/N --quiet
# and the merge job (--dependency=afterok:ARRAY --kill-on-invalid-dep=yes) runs
#   dualhex-sim merge DIR/shard_1 ... DIR/shard_N --out DIR
# writing DIR/batch.csv and DIR/batch.json; each run's trace and summary stay in
# DIR/shard_I/<run>/. Slurm logs go to DIR/slurm/. A shard whose runs were all flown
# succeeds even if some runs failed their expectations (exit 1 of dualhex-sim batch: the
# table says which); bad input or a crash fails the shard, and the merge job is then
# cancelled. The merge job exits 0 when the shards were merged (its log counts the runs
# that failed; batch.csv says which) and 2 when they cannot be merged.
#
# Prints "ARRAY_JOB_ID MERGE_JOB_ID" on stdout (messages go to stderr).
# Exit status: 0 submitted, 2 bad arguments, 3 sbatch failed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,29p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() {
  printf 'slurm_submit: error: %s\n' "$1" >&2
  [[ "${2:-}" == usage ]] && printf 'usage: scripts/slurm_submit.sh --shards N --out DIR [--jobs J] [--partition P] [--time T] [--dualhex-sim PATH] INPUT.xml...  (--help for more)\n' >&2
  exit 2
}
abs_path() { case "$1" in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac; }

shards="" jobs=1 partition="" time_limit="" sim="" out=""
inputs=()
while (($#)); do
  case "$1" in
    -h | --help)
      usage
      exit 0
      ;;
    --shards | --jobs | -j | --partition | --time | --dualhex-sim | --out | -o)
      (($# >= 2)) || die "$1 needs a value" usage
      case "$1" in
        --shards) shards="$2" ;;
        --jobs | -j) jobs="$2" ;;
        --partition) partition="$2" ;;
        --time) time_limit="$2" ;;
        --dualhex-sim) sim="$2" ;;
        --out | -o) out="$2" ;;
      esac
      shift 2
      ;;
    --*=*)
      opt="${1%%=*}" val="${1#*=}"
      shift
      set -- "$opt" "$val" "$@"
      ;;
    --)
      shift
      inputs+=("$@")
      break
      ;;
    -*) die "unknown option: $1" usage ;;
    *)
      inputs+=("$1")
      shift
      ;;
  esac
done

[[ -n "$shards" ]] || die "--shards N is required (number of array tasks)" usage
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards '$shards' is not a whole number >= 1"
((shards <= 10000)) || die "--shards $shards is more than 10000"
{ [[ "$jobs" =~ ^[1-9][0-9]*$ ]] && ((jobs <= 256)); } || die "--jobs '$jobs' is out of range; allowed: 1..256"
[[ -n "$out" ]] || die "--out DIR is required" usage
((${#inputs[@]} > 0)) || die "no INPUT.xml given (scenario or sweep files)" usage

if [[ -z "$sim" ]]; then
  if [[ -x "$ROOT/build/apps/dualhex-sim" ]]; then
    sim="$ROOT/build/apps/dualhex-sim"
  else
    sim="$(command -v dualhex-sim || true)"
    [[ -n "$sim" ]] || die "dualhex-sim not found (no $ROOT/build/apps/dualhex-sim, none on PATH); build it (scripts/setup.sh) or pass --dualhex-sim PATH"
  fi
fi
[[ -f "$sim" && -x "$sim" ]] || die "--dualhex-sim $sim: not an executable file"
sim="$(abs_path "$sim")"

abs_inputs=()
for f in "${inputs[@]}"; do
  [[ -f "$f" && -r "$f" ]] || die "$f: no such readable file (INPUT must be a scenario or sweep file)"
  abs_inputs+=("$(abs_path "$f")")
done

command -v sbatch >/dev/null 2>&1 || die "sbatch not found: run this on a Slurm login node (or install slurm-client)"

out="$(abs_path "$out")"
mkdir -p "$out/slurm" || die "$out: cannot create the output directory"

# The job scripts carry every value on their own lines (quoted with %q): no
# --export=VAR=... (slow on some clusters), nothing depends on the submit environment.
q_inputs="$(printf ' %q' "${abs_inputs[@]}")"
shard_script="$out/slurm/shard.sh"
merge_script="$out/slurm/merge.sh"
# shellcheck disable=SC2016 # the $... below are for the job scripts, not for here
{
  printf '#!/bin/bash\n'
  printf '# dualhex shard job, written by scripts/slurm_submit.sh: array task I of %d.\n' "$shards"
  printf 'i="${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}"\n'
  printf 'echo "dualhex shard $i/%d on $(hostname) (job ${SLURM_ARRAY_JOB_ID:-?}_$i)" >&2\n' "$shards"
  printf 'rc=0\n'
  printf '%q batch%s --out %q/shard_"$i" -j %d --shard "$i"/%d --quiet || rc=$?\n' \
    "$sim" "$q_inputs" "$out" "$jobs" "$shards"
  printf '# 1: every run flown, some failed their expectations: the shard is complete.\n'
  printf 'if [ "$rc" -eq 1 ]; then echo "dualhex shard $i: some runs failed their expectations (see the table)" >&2; exit 0; fi\n'
  printf 'if [ "$rc" -ne 0 ]; then echo "dualhex shard $i: FAILED: dualhex-sim batch exited $rc" >&2; fi\n'
  printf 'exit "$rc"\n'
} >"$shard_script"
# shellcheck disable=SC2016
{
  printf '#!/bin/bash\n'
  printf '# dualhex merge job, written by scripts/slurm_submit.sh.\n'
  printf 'dirs=()\n'
  printf 'for i in $(seq 1 %d); do dirs+=(%q/shard_"$i"); done\n' "$shards" "$out"
  printf '%q merge "${dirs[@]}" --out %q || exit 2\n' "$sim" "$out"
  printf '# Report how many runs failed their expectations (column "pass" of batch.csv).\n'
  printf 'awk -F, '"'"'NR == 1 { for (c = 1; c <= NF; c++) if ($c == "pass") p = c; next } { n++ } p && $p != "true" { bad++ } END { printf "dualhex merge: %%d runs, %%d failed\\n", n, bad }'"'"' %q/batch.csv >&2\n' "$out"
} >"$merge_script"
chmod 755 "$shard_script" "$merge_script"

common=(--parsable --chdir="$out")
[[ -n "$partition" ]] && common+=(--partition="$partition")

submit() {
  local id
  if ! id="$(sbatch "${common[@]}" "$@")"; then
    printf 'slurm_submit: error: sbatch failed: sbatch %s\n' "$*" >&2
    exit 3
  fi
  printf '%s\n' "${id%%;*}"
}

array_args=(--array="1-$shards" --job-name=dualhex-shard --cpus-per-task="$jobs"
  --output="$out/slurm/shard_%a.log")
[[ -n "$time_limit" ]] && array_args+=(--time="$time_limit")
array_id="$(submit "${array_args[@]}" "$shard_script")"

merge_id="$(submit --job-name=dualhex-merge --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --output="$out/slurm/merge.log" --time=10 "$merge_script")" || {
  scancel "$array_id" 2>/dev/null || true
  exit 3
}

printf 'slurm_submit: shards: job array %s (tasks 1-%d, %d CPU each), merge: job %s (after all shards succeed)\n' \
  "$array_id" "$shards" "$jobs" "$merge_id" >&2
printf 'slurm_submit: results: %s/batch.csv, logs: %s/slurm/\n' "$out" "$out" >&2
printf '%s %s\n' "$array_id" "$merge_id"
