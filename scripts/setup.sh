#!/usr/bin/env bash
# Installs the Debian packages rectatlas needs, only those missing. Idempotent; quick (no
# network) when everything is present.
set -euo pipefail

packages=(
  cmake make g++ pkg-config git
  libeigen3-dev libfmt-dev nlohmann-json3-dev libcli11-dev libstb-dev libtinyobjloader-dev
  libtbb-dev libpng-dev libtinygltf-dev libtinyexr-dev libgtest-dev libgmock-dev libbenchmark-dev
  libosd-dev                 # OpenSubdiv: Catmull–Clark refinement of the quad meshes
  libwebp-dev                # animated WebP of the fluid command's dye frames
  libcgal-dev libgmp-dev libmpfr-dev   # references of the geodesics and smoothing tests and benchmarks only
  clang libclang-rt-14-dev   # ASan+UBSan test build and libFuzzer
  clang-format clang-tidy    # scripts/lint.sh
  # the Python package (python/, setup.py), its tests and the Dask batch driver
  python3-dev python3-venv python3-pip python3-setuptools python3-wheel pybind11-dev
  python3-pybind11 python3-numpy python3-pytest python3-dask python3-distributed
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Khronos glTF validator (npm gltf-validator) for the GLB tests, into the git-ignored
# build/tools. Optional: without node, npm or the network the tests that need it skip.
validator_dir="$(dirname "$0")/../build/tools"
if [ ! -f "$validator_dir/node_modules/gltf-validator/package.json" ]; then
  if command -v npm >/dev/null 2>&1; then
    mkdir -p "$validator_dir"
    if ! npm install --prefix "$validator_dir" --no-audit --no-fund --silent --fetch-retries=1 \
        --fetch-timeout=30000 gltf-validator >/dev/null 2>&1; then
      echo "setup: warning: could not install the glTF validator (npm gltf-validator);" \
           "the glTF validation tests will skip" >&2
    fi
  else
    echo "setup: warning: npm is missing, so the glTF validation tests will skip" >&2
  fi
fi
