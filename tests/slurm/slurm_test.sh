#!/usr/bin/env bash
# shellcheck disable=SC2317 # cleanup and its helpers run from the EXIT trap
# End-to-end test of scripts/slurm_submit.sh against a real Slurm: starts a private
# one-node Slurm (munged, slurmctld, slurmd from Debian's packages) on localhost with all
# state in a temporary directory, and
#   1. submits a 4-run sweep of a 2 s hover (mass x 0.9 .. 1.2; the heaviest run fails its
#      expectation on purpose: a shard with failed runs is still a complete shard) as 2
#      shards plus the merge job, waits, and checks that the merged batch.csv equals the
#      unsharded local run (wall time aside);
#   2. submits the same sweep with a simulator that fails on shard 2, and checks that the
#      failure is reported quickly with the shard named and that the merge job never runs.
# Everything it started is stopped by PID on exit (trap), and it checks that nothing is
# left running.
#
#   tests/slurm/slurm_test.sh PATH/TO/dualhex-sim
#
# Exit status: 0 pass, 1 fail, 77 skipped (Slurm or munge missing and not installable).
# Environment: DUALHEX_SLURM_TIMEOUT (seconds per submission, default 120),
# DUALHEX_KEEP_TMP=1 keeps the temporary directory.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TEMPLATE="$ROOT/tests/slurm/slurm.conf.in"
TIMEOUT="${DUALHEX_SLURM_TIMEOUT:-120}"
START_NS="$(date +%s%N)"

elapsed() { printf '%.1f' "$(($(date +%s%N) - START_NS))e-9"; }
log() { printf 'slurm_test [%ss]: %s\n' "$(elapsed)" "$*" >&2; }
fail() {
  log "FAIL: $*"
  exit 1
}
skip() {
  log "SKIP: $*"
  exit 77
}

(($# == 1)) || {
  echo "usage: tests/slurm/slurm_test.sh PATH/TO/dualhex-sim" >&2
  exit 2
}
SIM="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[[ -x "$SIM" ]] || fail "$1: not an executable"

# --- packages ------------------------------------------------------------------------
PACKAGES=(slurmctld slurmd slurm-client munge)
have_all() {
  local c
  for c in munged slurmctld slurmd sbatch scontrol scancel squeue; do
    command -v "$c" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin:/sbin" command -v "$c" >/dev/null 2>&1 || return 1
  done
}
export PATH="$PATH:/usr/sbin:/sbin"
if ! have_all; then
  [[ "$(id -u)" -eq 0 ]] || skip "Slurm/munge not installed (${PACKAGES[*]}) and not root: cannot install them"
  command -v apt-get >/dev/null 2>&1 || skip "Slurm/munge not installed and no apt-get to install ${PACKAGES[*]}"
  log "installing ${PACKAGES[*]}"
  apt_install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${PACKAGES[@]}" >"$1" 2>&1; }
  if ! apt_install /tmp/dualhex-slurm-apt.log; then
    { apt-get update -q >/tmp/dualhex-slurm-apt.log 2>&1 && apt_install /tmp/dualhex-slurm-apt.log; } ||
      skip "apt-get install ${PACKAGES[*]} failed: $(tail -n 3 /tmp/dualhex-slurm-apt.log | tr '\n' ' ')"
  fi
  have_all || skip "installed ${PACKAGES[*]} but munged/slurmctld/slurmd/sbatch are still missing"
fi
[[ "$(id -u)" -eq 0 ]] || skip "the private Slurm runs its daemons as root (SlurmUser=root); run as root"
[[ -f "$TEMPLATE" ]] || fail "$TEMPLATE missing"

# --- private cluster -------------------------------------------------------------------
T="$(mktemp -d /tmp/dualhex-slurm.XXXXXX)" || fail "mktemp failed"
chmod 755 "$T"
MUNGED_PID="" CTLD_PID="" SLURMD_PID=""

# PIDs of the processes that have their working directory, an open file or their command
# line inside $T, except this shell and its own bash/python helpers (one pass over /proc).
procs_in_tmp() {
  /usr/bin/python3 - "$T" "$$" <<'PY'
import os, sys
tmp, me = sys.argv[1], sys.argv[2]
def ppid(p):
    try:
        with open("/proc/%s/stat" % p) as f:
            return f.read().rsplit(")", 1)[1].split()[1]
    except OSError:
        return "0"
def ours(p):  # p is this shell or one of its descendants
    while p not in ("0", "1"):
        if p == me:
            return True
        p = ppid(p)
    return False
for p in filter(str.isdigit, os.listdir("/proc")):
    if p == str(os.getpid()):
        continue
    try:
        with open("/proc/%s/comm" % p) as f:
            comm = f.read().strip()
        with open("/proc/%s/cmdline" % p, "rb") as f:
            cmd = f.read().decode(errors="replace")
        paths = [os.readlink("/proc/%s/cwd" % p)]
        paths += [os.readlink("/proc/%s/fd/%s" % (p, fd)) for fd in os.listdir("/proc/%s/fd" % p)]
    except OSError:
        continue
    if comm in ("bash", "python3", "sed", "cat") and ours(p):
        continue
    if tmp in cmd or any(x == tmp or x.startswith(tmp + "/") for x in paths):
        print(p)
PY
}

stop_pid() { # PID NAME: TERM, wait up to 5 s, then KILL
  local pid="$1" i
  [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null
  for i in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    log "$2 (pid $pid) ignored SIGTERM; killing it"
    kill -KILL "$pid" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
  return 0
}

cleanup() {
  local rc=$? left pid
  trap - EXIT
  if [[ -n "$CTLD_PID" ]] && kill -0 "$CTLD_PID" 2>/dev/null; then
    scancel --quiet --user=root 2>/dev/null # our private cluster only (SLURM_CONF)
    # Let slurmd's steps end before stopping slurmd.
    for _ in $(seq 50); do
      [[ -z "$(squeue -h -o %i 2>/dev/null)" ]] && ! compgen -G "$T/spool/localhost_[0-9]*" >/dev/null && break
      sleep 0.1
    done
  fi
  stop_pid "$SLURMD_PID" slurmd
  stop_pid "$CTLD_PID" slurmctld
  stop_pid "$MUNGED_PID" munged
  left="$(procs_in_tmp)"
  if [[ -n "$left" ]]; then
    log "FAIL: processes left running after teardown: $(ps -o pid=,comm= -p "$(echo "$left" | tr '\n' , | sed 's/,$//')" | tr '\n' ';'); killing them"
    for pid in $left; do kill -KILL "$pid" 2>/dev/null; done
    rc=1
  fi
  if ((rc != 0 && rc != 77)); then
    for f in "$T"/log/*.log "$T"/out*/slurm/*.log; do
      [[ -f "$f" ]] || continue
      log "--- last lines of ${f#"$T"/}:"
      tail -n 8 "$f" >&2
    done
  fi
  if [[ "${DUALHEX_KEEP_TMP:-0}" == 1 ]]; then log "kept $T"; else rm -rf "$T"; fi
  log "$( ((rc == 0)) && echo PASS || echo "exit $rc") (total $(elapsed) s)"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

mkdir -p "$T/munge" "$T/etc" "$T/state" "$T/spool" "$T/log" "$T/in" "$T/tmp"
chmod 755 "$T/munge" # munged: the socket's directory must be world-executable
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$T/munge/munge.key"
SOCKET="$T/munge/munge.socket.2"

# Two free TCP ports for slurmctld and slurmd.
read -r CTLD_PORT SLURMD_PORT < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])') || fail "cannot find free ports"

sed -e "s|@T@|$T|g" -e "s|@SOCKET@|$SOCKET|g" -e "s|@CTLD_PORT@|$CTLD_PORT|g" \
  -e "s|@SLURMD_PORT@|$SLURMD_PORT|g" -e "s|@CPUS@|$(nproc)|g" "$TEMPLATE" >"$T/etc/slurm.conf"
export SLURM_CONF="$T/etc/slurm.conf"
unset SLURM_JOB_ID SLURM_JOBID SLURM_ARRAY_JOB_ID SLURM_ARRAY_TASK_ID

munged -F --force --socket="$SOCKET" --key-file="$T/munge/munge.key" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" >"$T/log/munged.out" 2>&1 &
MUNGED_PID=$!
for _ in $(seq 100); do
  [[ -S "$SOCKET" ]] && break
  kill -0 "$MUNGED_PID" 2>/dev/null || fail "munged exited: $(cat "$T/log/munged.out" "$T/log/munged.log" 2>/dev/null | tail -n 3)"
  sleep 0.05
done
[[ -S "$SOCKET" ]] || fail "munged did not create $SOCKET within 5 s"

slurmctld -D -c -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
CTLD_PID=$!
slurmd -D -N localhost -f "$SLURM_CONF" >"$T/log/slurmd.out" 2>&1 &
SLURMD_PID=$!
log "started munged ($MUNGED_PID), slurmctld ($CTLD_PID, port $CTLD_PORT), slurmd ($SLURMD_PID, port $SLURMD_PORT) in $T"

# The local, unsharded reference run meanwhile (the cluster takes a few seconds to start).
cat >"$T/in/hover.xml" <<EOF
<scenario name="hover" description="2 s hover for the Slurm test.">
  <model file="$ROOT/models/scene.xml"/>
  <simulation duration="2" trace_rate="50"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
  <expect metric="position_rms_m" max="0.04"/>
</scenario>
EOF
cat >"$T/in/sweep.xml" <<'EOF'
<sweep name="hover_mass" scenario="hover.xml" mode="grid">
  <param name="vehicle.mass_scale" values="0.9 1.0 1.1 1.2"/>
</sweep>
EOF
"$SIM" batch "$T/in/sweep.xml" --out "$T/local" -j 1 --quiet >"$T/log/local.out" 2>&1 &
LOCAL_PID=$!

node_state=""
for _ in $(seq 300); do
  kill -0 "$CTLD_PID" 2>/dev/null || fail "slurmctld exited: $(tail -n 3 "$T/log/slurmctld.out")"
  kill -0 "$SLURMD_PID" 2>/dev/null || fail "slurmd exited: $(tail -n 3 "$T/log/slurmd.out")"
  node_state="$(scontrol -o show node localhost 2>/dev/null | sed -n 's/.* State=\([^ ]*\).*/\1/p')"
  [[ "$node_state" == IDLE* ]] && break
  sleep 0.1
done
[[ "$node_state" == IDLE* ]] || fail "node localhost not idle after 30 s (state '${node_state:-unknown}')"
log "cluster up: node localhost $node_state"

rc=0
wait "$LOCAL_PID" || rc=$?
# 1: every run flown, the heavy one failed its expectation (as intended).
((rc == 1)) || fail "local unsharded batch exited $rc, expected 1: $(tail -n 5 "$T/log/local.out")"
[[ -f "$T/local/batch.csv" ]] || fail "local batch wrote no batch.csv"

# job_field LINE FIELD: the value of FIELD= in one line of scontrol -o show job.
job_field() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" <<<" $1"; }

# wait_for ARRAY_ID MERGE_ID: polls scontrol until the merge job ends or a shard fails.
# Sets RESULT to merged | shard_failed | merge_failed | merge_cancelled | timeout, and
# FAILED_SHARD / FAILED_EXIT for a failed shard.
wait_for() {
  local array="$1" merge="$2" deadline=$(($(date +%s) + TIMEOUT)) line state task
  RESULT="" FAILED_SHARD="" FAILED_EXIT=""
  while (($(date +%s) < deadline)); do
    while IFS= read -r line; do
      [[ -n "$line" ]] || continue
      state="$(job_field "$line" JobState)" task="$(job_field "$line" ArrayTaskId)"
      case "$state" in
        FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
          RESULT=shard_failed FAILED_SHARD="$task" FAILED_EXIT="$(job_field "$line" ExitCode) ($state)"
          return
          ;;
      esac
    done < <(scontrol -o show job "$array" 2>/dev/null)
    line="$(scontrol -o show job "$merge" 2>/dev/null)"
    case "$(job_field "$line" JobState)" in
      COMPLETED) RESULT=merged && return ;;
      FAILED | TIMEOUT | NODE_FAIL) RESULT=merge_failed && return ;;
      CANCELLED) RESULT=merge_cancelled && return ;;
    esac
    sleep 0.2
  done
  RESULT=timeout
}

# merge_state MERGE_ID: the merge job's state and reason, once it has settled (10 s max).
merge_settled() {
  local line state
  for _ in $(seq 50); do
    line="$(scontrol -o show job "$1" 2>/dev/null)"
    state="$(job_field "$line" JobState)"
    [[ "$state" != PENDING && "$state" != RUNNING ]] && break
    sleep 0.2
  done
  printf '%s %s\n' "$state" "$(job_field "$line" Reason)"
}

strip_wall() { sed 's/,[^,]*$//' "$1"; } # batch.csv without its last column, wall_time_s

# --- 1. a sweep in 2 shards equals the unsharded run ----------------------------------------
t1="$(date +%s%N)"
ids="$("$ROOT/scripts/slurm_submit.sh" --shards 2 --jobs 1 --time 5 --dualhex-sim "$SIM" --out "$T/out1" \
  "$T/in/sweep.xml" 2>"$T/log/submit1.err")" || fail "slurm_submit.sh failed: $(cat "$T/log/submit1.err")"
read -r array merge <<<"$ids"
[[ "$array" =~ ^[0-9]+$ && "$merge" =~ ^[0-9]+$ ]] || fail "slurm_submit.sh printed '$ids', not two job ids"
log "submitted: shards job array $array, merge job $merge"
wait_for "$array" "$merge"
case "$RESULT" in
  merged) ;;
  shard_failed) fail "shard $FAILED_SHARD (job ${array}_$FAILED_SHARD) failed: exit $FAILED_EXIT; log $T/out1/slurm/shard_$FAILED_SHARD.log" ;;
  timeout) fail "no merged result within ${TIMEOUT}s: $(scontrol -o show job "$merge" | grep -o 'JobState=[^ ]* Reason=[^ ]*')" ;;
  *) fail "merge job $merge ended $RESULT: $(tail -n 3 "$T/out1/slurm/merge.log" 2>/dev/null)" ;;
esac
log "merged in $(printf '%.1f' "$(($(date +%s%N) - t1))e-9") s"
[[ -f "$T/out1/batch.csv" ]] || fail "merge job completed but $T/out1/batch.csv is missing"
for i in 1 2; do
  [[ -f "$T/out1/shard_$i/batch.csv" ]] || fail "shard $i wrote no batch.csv"
done
if ! diff <(strip_wall "$T/local/batch.csv") <(strip_wall "$T/out1/batch.csv") >"$T/log/diff1.txt"; then
  fail "merged batch.csv differs from the unsharded run: $(head -n 10 "$T/log/diff1.txt")"
fi
rows="$(($(wc -l <"$T/out1/batch.csv") - 1))"
((rows == 4)) || fail "merged batch.csv has $rows runs, expected 4"
grep -q "dualhex merge: 4 runs, 1 failed" "$T/out1/slurm/merge.log" ||
  fail "merge.log does not count 4 runs, 1 failed: $(cat "$T/out1/slurm/merge.log")"
log "ok: merged batch.csv of $rows runs (1 failed on purpose) equals the unsharded run (except wall_time_s)"

# --- 2. a failing shard is reported, named, and the merge never runs -----------------------
cat >"$T/in/failing-sim" <<EOF
#!/bin/sh
# dualhex-sim, except that shard 2/2 fails with bad input.
for a in "\$@"; do
  if [ "\$a" = 2/2 ]; then echo "failing-sim: shard 2/2 fails on purpose" >&2; exit 2; fi
done
exec "$SIM" "\$@"
EOF
chmod 755 "$T/in/failing-sim"
t2="$(date +%s%N)"
ids="$("$ROOT/scripts/slurm_submit.sh" --shards 2 --time 5 --dualhex-sim "$T/in/failing-sim" --out "$T/out2" \
  "$T/in/sweep.xml" 2>"$T/log/submit2.err")" || fail "slurm_submit.sh failed: $(cat "$T/log/submit2.err")"
read -r array merge <<<"$ids"
wait_for "$array" "$merge"
took="$(printf '%.1f' "$(($(date +%s%N) - t2))e-9")"
[[ "$RESULT" == shard_failed ]] || fail "the failing shard was not detected: result '$RESULT' after $took s"
[[ "$FAILED_SHARD" == 2 ]] || fail "expected shard 2 to fail, got shard '$FAILED_SHARD'"
grep -q "FAILED: dualhex-sim batch exited 2" "$T/out2/slurm/shard_2.log" ||
  fail "shard 2's log does not say why it failed: $(cat "$T/out2/slurm/shard_2.log")"
log "ok: shard 2 (job ${array}_2) failed with exit $FAILED_EXIT, detected after $took s"
read -r mstate mreason <<<"$(merge_settled "$merge")"
[[ "$mstate" == CANCELLED ]] || fail "merge job $merge is $mstate ($mreason) after shard 2 failed; expected CANCELLED"
[[ ! -e "$T/out2/batch.csv" ]] || fail "the merge ran although shard 2 failed ($T/out2/batch.csv exists)"
log "ok: merge job $merge $mstate ($mreason), no merged batch.csv"
exit 0
