#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build (Release) and run the demo on a built-in
# mesh. Results go to out/demo/. Extra arguments go to `rectatlas demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
build/release/apps/rectatlas/rectatlas demo -o out/demo --overwrite "$@"
