#!/usr/bin/env bash
# The long fuzzing run: every fuzz target of scripts/fuzz.sh for MINUTES each (default 10, so an
# hour for the six targets), keeping what each finds in BUILD_DIR/fuzz-corpus/<target> so that
# the next long run starts where this one stopped. Not part of scripts/test.sh, which fuzzes each
# target for 15 seconds; run it before a release or after changing a reader or mesh::repair.
#   bench/fuzz_long.sh [MINUTES] [BUILD_DIR] [TARGET...]
# BUILD_DIR (default build/fuzz-long) is configured like scripts/fuzz.sh's (clang, ASan+UBSan,
# the fuzz targets) if it has no CMake cache yet. Findings: BUILD_DIR/fuzz-<target>-crash-* etc.;
# reproduce one with BUILD_DIR/tests/fuzz/fuzz_<target> FILE. Exit status 1 when any target
# found something.
set -euo pipefail

minutes=${1:-10}
build=${2:-build/fuzz-long}
shift $(( $# < 2 ? $# : 2 ))
root=$(cd "$(dirname "$0")/.." && pwd)
if ! [[ $minutes =~ ^[1-9][0-9]*$ ]]; then
  echo "MINUTES must be a positive whole number, got '$minutes'" >&2
  exit 2
fi
mkdir -p "$build/fuzz-corpus"
FUZZ_CORPUS_DIR=$(cd "$build/fuzz-corpus" && pwd) \
  exec "$root/scripts/fuzz.sh" "$(( minutes * 60 ))" "$build" "$@"
