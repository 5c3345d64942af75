# shellcheck shell=bash
# Shared helpers for the dualhex shell scripts. Source it, do not run it:
#   . "$(dirname "${BASH_SOURCE[0]}")/common.sh"
# Defines DUALHEX_ROOT (absolute path of the repository root) and small helpers.

DUALHEX_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# dualhex_log TAG MESSAGE...: one short progress line on stderr.
dualhex_log() {
  local tag="$1"
  shift
  printf 'dualhex %s: %s\n' "$tag" "$*" >&2
}

# dualhex_die TAG MESSAGE...: print an error and exit 1.
dualhex_die() {
  local tag="$1"
  shift
  printf 'dualhex %s: error: %s\n' "$tag" "$*" >&2
  exit 1
}

# dualhex_abs_dir DIR: DIR made absolute; a relative DIR is taken relative to the
# repository root (so the scripts behave the same from any working directory).
dualhex_abs_dir() {
  case "$1" in
    /*) printf '%s\n' "$1" ;;
    *) printf '%s\n' "$DUALHEX_ROOT/$1" ;;
  esac
}

# dualhex_pretty_dir DIR: DIR relative to the repository root when inside it
# (for messages), with a trailing slash.
dualhex_pretty_dir() {
  local d="${1%/}"
  case "$d" in
    "$DUALHEX_ROOT") printf './\n' ;;
    "$DUALHEX_ROOT"/*) printf '%s/\n' "${d#"$DUALHEX_ROOT"/}" ;;
    *) printf '%s/\n' "$d" ;;
  esac
}

# dualhex_nproc: number of parallel jobs for builds and tests.
dualhex_nproc() {
  nproc 2>/dev/null || getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2
}

# dualhex_lsan_works WORKDIR: succeed when LeakSanitizer can run here. LSan needs
# to stop the process's threads (ptrace-like); in some sandboxes it dies with
# "LeakSanitizer has encountered a fatal error". Probe with a leak-free program.
dualhex_lsan_works() {
  local dir="$1" cxx="${CXX:-c++}" out
  mkdir -p "$dir"
  printf 'int main() { return 0; }\n' >"$dir/lsan_probe.cc"
  "$cxx" -fsanitize=address "$dir/lsan_probe.cc" -o "$dir/lsan_probe" >/dev/null 2>&1 || return 1
  out="$(ASAN_OPTIONS=detect_leaks=1 "$dir/lsan_probe" 2>&1)" || return 1
  case "$out" in
    *LeakSanitizer*) return 1 ;;
  esac
  return 0
}
