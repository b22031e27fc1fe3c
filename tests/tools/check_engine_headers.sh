#!/usr/bin/env bash
# Fails when any engine source includes a GL, GLFW, EGL or ImGui header: the engine
# must build and run with no display stack.
set -u
dir=${1:?usage: check_engine_headers.sh ENGINE_DIR}
[ -d "$dir" ] || { echo "no such directory: $dir"; exit 2; }
hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](imgui|GL/|GLES|GLFW|EGL/|glad|epoxy|backends/imgui)' \
  --include='*.h' --include='*.hpp' --include='*.cc' --include='*.cpp' "$dir")
if [ -n "$hits" ]; then
  echo "engine/ must not include GL/GLFW/EGL/ImGui headers:"
  echo "$hits"
  exit 1
fi
n=$(find "$dir" -name '*.h' -o -name '*.cc' | wc -l)
echo "engine is headless: $n files checked, no GL/GLFW/EGL/ImGui includes"
