#!/usr/bin/env bash
# Install the Debian packages dualhex needs (only when some are missing), then
# configure and build with CMake.
#
#   scripts/setup.sh [EXTRA CMAKE ARGS...]
#
# Environment:
#   BUILD_DIR   build directory (default build/; relative paths are relative to
#               the repository root)
#   BUILD_TYPE  CMAKE_BUILD_TYPE (default Release)
#
# Examples:
#   scripts/setup.sh
#   BUILD_DIR=build-sanitize BUILD_TYPE=RelWithDebInfo scripts/setup.sh -DDUALHEX_SANITIZE=ON
set -euo pipefail

# shellcheck source=scripts/common.sh
. "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ROOT="$DUALHEX_ROOT"

PACKAGES=(
  build-essential
  cmake
  pkg-config
  libmujoco-dev
  libmujoco-samples
  libqhull-dev
  libeigen3-dev
  libtinyxml2-dev
  libgtest-dev
  libgmock-dev
  libcli11-dev
  nlohmann-json3-dev
  libosmesa6-dev
  ffmpeg
  python3-matplotlib
  python3-numpy
  libbenchmark-dev
  libstb-dev
  time
)

case "${1:-}" in
  -h | --help)
    sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    exit 0
    ;;
esac

# --- packages ----------------------------------------------------------------
missing=()
for pkg in "${PACKAGES[@]}"; do
  status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]} == 0)); then
  dualhex_log setup "all ${#PACKAGES[@]} packages already installed"
else
  SUDO=()
  if [[ "$(id -u)" -ne 0 ]]; then
    if command -v sudo >/dev/null 2>&1; then
      SUDO=(sudo)
    else
      dualhex_die setup "missing packages (${missing[*]}) and not root; run as root or install sudo"
    fi
  fi
  dualhex_log setup "installing ${#missing[@]} packages: ${missing[*]}"
  "${SUDO[@]}" apt-get update -q
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# --- configure and build -----------------------------------------------------
build_dir="$(dualhex_abs_dir "${BUILD_DIR:-build}")"
build_type="${BUILD_TYPE:-Release}"
jobs="$(dualhex_nproc)"

dualhex_log setup "configuring $(dualhex_pretty_dir "$build_dir") ($build_type${*:+, $*})"
cmake -S "$ROOT" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" "$@"

dualhex_log setup "building in $(dualhex_pretty_dir "$build_dir") with $jobs jobs"
cmake --build "$build_dir" -j "$jobs"

dualhex_log setup "done: $(dualhex_pretty_dir "$build_dir")"
