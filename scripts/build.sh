#!/usr/bin/env bash
# Configures and builds one of the project's build folders.
#   scripts/build.sh release   Release build of the library, CLI, Python module, tests and
#                              benchmarks: build/release
#   scripts/build.sh asan      clang ASan+UBSan build of the tests and fuzz targets: build/asan
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
werror=ON
# The Python module is built for the interpreter that has Debian's numpy and pybind11, if any.
if python=$(scripts/python.sh); then
  python_flags=(-DRECTATLAS_BUILD_PYTHON=ON "-DPython_EXECUTABLE=$python")
else
  python_flags=(-DRECTATLAS_BUILD_PYTHON=OFF)
fi
case "${1:-release}" in
  release)
    cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DRECTATLAS_WERROR=$werror \
      "${python_flags[@]}" >/dev/null
    cmake --build build/release -j"$jobs"
    ;;
  asan)
    CC=clang CXX=clang++ cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DRECTATLAS_SANITIZE=ON -DRECTATLAS_BUILD_FUZZ=ON -DRECTATLAS_BUILD_BENCH=OFF \
      -DRECTATLAS_BUILD_PYTHON=OFF \
      -DRECTATLAS_WERROR=$werror >/dev/null
    cmake --build build/asan -j"$jobs"
    ;;
  *)
    echo "usage: scripts/build.sh [release|asan]" >&2
    exit 2
    ;;
esac
