#!/usr/bin/env bash
# Fuzzes each mesh reader (then repair) with libFuzzer for SECONDS each (default 30) and fails if
# any target finds a crash, a sanitizer report, a timeout or an out-of-memory input.
#   scripts/fuzz.sh [SECONDS] [BUILD_DIR]
# BUILD_DIR (default build-fuzz) is configured with clang, ASan+UBSan and the fuzz targets when
# it has no CMake cache yet. Findings are written as BUILD_DIR/fuzz-<format>-crash-* etc.
set -euo pipefail

seconds=${1:-30}
build=${2:-build-fuzz}
root=$(cd "$(dirname "$0")/.." && pwd)

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DRECTATLAS_BUILD_FUZZ=ON -DRECTATLAS_SANITIZE=ON \
    -DRECTATLAS_BUILD_TESTS=OFF -DRECTATLAS_BUILD_BENCH=OFF
fi
cmake --build "$build" -j"$(nproc)" --target fuzz_obj fuzz_ply fuzz_off fuzz_stl

failed=()
for format in obj ply off stl; do
  # Work on a copy so the checked-in seed corpus only ever holds hand-written files.
  corpus=$(mktemp -d)
  trap 'rm -rf "$corpus"' EXIT
  cp "$root/tests/fuzz/corpus/$format/"* "$corpus/"
  echo "== fuzz_$format for ${seconds}s"
  # -max_len: large enough for multi-element binary PLY, small enough to keep runs fast.
  if ! "$build/tests/fuzz/fuzz_$format" "$corpus" -max_total_time="$seconds" \
      -max_len=16384 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$build/fuzz-$format-"; then
    failed+=("fuzz_$format")
  fi
  rm -rf "$corpus"
done

if (( ${#failed[@]} > 0 )); then
  echo "fuzzing found problems in: ${failed[*]} (inputs under $build/fuzz-*)" >&2
  exit 1
fi
echo "fuzzing: no findings"
