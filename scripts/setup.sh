#!/usr/bin/env bash
# panopose setup: installs every Debian package the project needs.
# Idempotent and non-interactive; returns in about a second when all is installed.
# Usage: scripts/setup.sh [--headless]   (--headless skips the GUI/display stack)
set -euo pipefail

headless=0
for a in "$@"; do
  case "$a" in
    --headless) headless=1 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$a'" >&2; exit 2 ;;
  esac
done

pkgs=(
  build-essential cmake pkg-config ninja-build ccache
  libopencv-dev libeigen3-dev libceres-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-onnx
)
if [ "$headless" -eq 0 ]; then
  pkgs+=(
    libimgui-dev libglfw3-dev libgl-dev libegl-dev libosmesa6-dev
    libgl1-mesa-dri libegl-mesa0 xvfb xauth fonts-dejavu-core
  )
fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#pkgs[@]} packages present"
  exit 0
fi

echo "setup.sh: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup.sh: done"
