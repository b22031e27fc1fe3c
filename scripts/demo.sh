#!/usr/bin/env bash
# Quick-start command 1: set up, build, and open the GUI on the built-in demo scene
# (generated into the cache directory on first run; no shared data needed).
# Any arguments are passed to panopose (e.g. a project file).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
exec build/app/panopose "$@"
