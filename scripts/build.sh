#!/usr/bin/env bash
# Configures and builds one of the project's build folders.
#   scripts/build.sh release   Release build of the library, CLI, tests and benchmarks: build/release
#   scripts/build.sh asan      clang ASan+UBSan build of the tests and fuzz targets: build/asan
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
werror=ON
case "${1:-release}" in
  release)
    cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DRECTATLAS_WERROR=$werror >/dev/null
    cmake --build build/release -j"$jobs"
    ;;
  asan)
    CC=clang CXX=clang++ cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DRECTATLAS_SANITIZE=ON -DRECTATLAS_BUILD_FUZZ=ON -DRECTATLAS_BUILD_BENCH=OFF \
      -DRECTATLAS_WERROR=$werror >/dev/null
    cmake --build build/asan -j"$jobs"
    ;;
  *)
    echo "usage: scripts/build.sh [release|asan]" >&2
    exit 2
    ;;
esac
