#!/usr/bin/env bash
# panopose fetch_models: gets the MediaPipe BlazePose landmark models and converts
# them to ONNX for the built-in detector. Idempotent: when the converted files and
# their manifest are present and intact it returns at once.
#
#   source : npm package @mediapipe/pose@0.5.1675469404 (Google, Apache-2.0), fetched
#            with `npm pack` (only the npm registry is needed)
#   output : <cache>/models/mediapipe-pose-0.5.1675469404/
#              pose_landmark_{lite,full,heavy}.onnx   converted by tools/models/tflite_to_onnx.py
#              LICENSE, NOTICE                         Apache-2.0 notice; says the files were converted
#              MANIFEST.sha256                         checksums of the inputs and outputs
#            cache = $PANOPOSE_CACHE_DIR, else $XDG_CACHE_HOME/panopose, else ~/.cache/panopose
#   needs  : npm, python3 with numpy + onnx (Debian: python3-numpy python3-onnx; scripts/setup.sh)
# Usage: scripts/fetch_models.sh [--variants "lite full heavy"] [--force]
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
variants="lite full heavy"
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --variants) variants="$2"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "fetch_models.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

package="@mediapipe/pose@0.5.1675469404"
tarball="mediapipe-pose-0.5.1675469404.tgz"
tarball_sha256="8bb349a7b3a3ba699df23be804ddd3b3eab810b50b15406894be257859388a84"
declare -A tflite_sha256=(
  [lite]=f17bfbecadb61c3be1baa8b8d851cc6619c870a87167b32848ad20db306b9d61
  [full]=e9a5c5cb17f736fafd4c2ec1da3b3d331d6edbe8a0d32395855aeb2cdfd64b9f
  [heavy]=59e42d71bcd44cbdbabc419f0ff76686595fd265419566bd4009ef703ea8e1fe
)

if [ -n "${PANOPOSE_CACHE_DIR:-}" ]; then cache="$PANOPOSE_CACHE_DIR"
elif [ -n "${XDG_CACHE_HOME:-}" ]; then cache="$XDG_CACHE_HOME/panopose"
else cache="$HOME/.cache/panopose"; fi
out="$cache/models/mediapipe-pose-0.5.1675469404"
dl="$cache/downloads"
mkdir -p "$out" "$dl"

# Debian's python3 (python3-onnx lives there), whatever python3 comes first on PATH.
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if ! "$py" -c "import numpy, onnx" 2>/dev/null; then
  echo "fetch_models.sh: $py lacks numpy/onnx; run scripts/setup.sh (python3-numpy python3-onnx)" >&2
  exit 1
fi

if ! command -v npm >/dev/null 2>&1; then
  if [ ! -f "$dl/$tarball" ]; then
    echo "fetch_models.sh: npm is needed to fetch $package (install Node.js/npm, or put $tarball into $dl)" >&2
    exit 1
  fi
fi

verify() {  # all requested outputs present and matching the manifest
  [ -f "$out/MANIFEST.sha256" ] || return 1
  for v in $variants; do
    grep -q " pose_landmark_$v.onnx\$" "$out/MANIFEST.sha256" || return 1
  done
  (cd "$out" && sha256sum --quiet -c MANIFEST.sha256 >/dev/null 2>&1)
}

if [ "$force" -eq 0 ] && verify; then
  echo "fetch_models.sh: models present in $out"
  exit 0
fi

start=$(date +%s)
if [ ! -f "$dl/$tarball" ] || ! echo "$tarball_sha256  $dl/$tarball" | sha256sum --quiet -c - 2>/dev/null; then
  echo "fetch_models.sh: npm pack $package"
  (cd "$dl" && npm pack --silent "$package" >/dev/null)
fi
echo "$tarball_sha256  $dl/$tarball" | sha256sum --quiet -c - || {
  echo "fetch_models.sh: $dl/$tarball has an unexpected checksum" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
tar -xzf "$dl/$tarball" -C "$work"
manifest="$work/MANIFEST.sha256"
: > "$manifest"
for v in $variants; do
  src="$work/package/pose_landmark_$v.tflite"
  echo "${tflite_sha256[$v]}  $src" | sha256sum --quiet -c - || {
    echo "fetch_models.sh: $src has an unexpected checksum" >&2; exit 1; }
  "$py" "$here/tools/models/tflite_to_onnx.py" "$src" "$out/pose_landmark_$v.onnx"
  (cd "$out" && sha256sum "pose_landmark_$v.onnx") >> "$manifest"
done

if [ -f /usr/share/common-licenses/Apache-2.0 ]; then
  cp /usr/share/common-licenses/Apache-2.0 "$out/LICENSE"
else
  echo "Apache License, Version 2.0: https://www.apache.org/licenses/LICENSE-2.0" > "$out/LICENSE"
fi
cat > "$out/NOTICE" <<NOTICE
MediaPipe Pose landmark models (pose_landmark_lite/full/heavy)
Copyright Google LLC. Licensed under the Apache License, Version 2.0 (see LICENSE).
Source: npm package $package (sha256 of $tarball: $tarball_sha256).

MODIFIED: these files were converted from the original TFLite format to ONNX by
panopose (tools/models/tflite_to_onnx.py): NHWC -> NCHW layout, FP16 weights
expanded to FP32, fused activations written as separate operators. The weights
and the network are otherwise unchanged.
NOTICE
(cd "$out" && sha256sum LICENSE NOTICE) >> "$manifest"
mv "$manifest" "$out/MANIFEST.sha256"
verify || { echo "fetch_models.sh: verification failed in $out" >&2; exit 1; }
echo "fetch_models.sh: converted ${variants} into $out in $(( $(date +%s) - start )) s"
