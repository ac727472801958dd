#!/usr/bin/env bash
# Quick start, part 2: install what is missing, then build and run the whole test suite twice
# (Release, then clang ASan+UBSan), install the Python package into a venv and run its pytest
# tests, check formatting and lint (scripts/lint.sh) and run each fuzz target for a short
# bounded time.
#   FUZZ_SECONDS=N   seconds per fuzz target (default 15; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
scripts/setup.sh

echo "== release build and tests"
scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j"$jobs"

echo "== formatting and lint"
scripts/lint.sh build/release

echo "== Python package: pip install into a venv, then pytest"
python=$(scripts/python.sh)
rm -rf build/venv
"$python" -m venv --system-site-packages build/venv
# The module and CLI of build/release, brought up to date, not a second build of everything.
RECTATLAS_BUILD_DIR=build/release build/venv/bin/python -m pip install --quiet \
  --no-build-isolation --no-index .
build/venv/bin/python -m pytest -q python/tests

echo "== install, then find_package(rectatlas) from another project"
rm -rf build/install-check
cmake --install build/release --prefix build/install-check/prefix >/dev/null
cmake -S tests/install -B build/install-check/consumer -DCMAKE_PREFIX_PATH="$PWD/build/install-check/prefix" >/dev/null
cmake --build build/install-check/consumer >/dev/null
build/install-check/consumer/consumer

echo "== ASan+UBSan build and tests"
scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j"$jobs"

fuzz_seconds=${FUZZ_SECONDS:-15}
if [ "$fuzz_seconds" -gt 0 ]; then
  echo "== fuzzing, ${fuzz_seconds}s per reader"
  scripts/fuzz.sh "$fuzz_seconds" build/asan
fi
echo "all tests passed"
