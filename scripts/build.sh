#!/usr/bin/env bash
# Installs the Debian packages (scripts/setup.sh) and builds panopose into build/.
# Usage: scripts/build.sh [--headless] [extra cmake -D options...]
#   --headless   engine + CLI + engine tests only (no GUI, no display stack)
set -euo pipefail
cd "$(dirname "$0")/.."
headless=()
gui=ON
cmake_args=()
for a in "$@"; do
  case "$a" in
    --headless) headless=(--headless); gui=OFF ;;
    *) cmake_args+=("$a") ;;
  esac
done
scripts/setup.sh "${headless[@]}"
build_dir=${PANOPOSE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPANOPOSE_BUILD_GUI="$gui" "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
