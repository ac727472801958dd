#!/usr/bin/env bash
# Installs the Debian packages rectatlas needs, only those missing. Idempotent; quick (no
# network) when everything is present.
set -euo pipefail

packages=(
  cmake make g++ pkg-config git
  libeigen3-dev libfmt-dev nlohmann-json3-dev libcli11-dev libstb-dev libtinyobjloader-dev
  libtbb-dev libtinygltf-dev libtinyexr-dev libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev   # ASan+UBSan test build and libFuzzer
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
