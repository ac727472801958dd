#!/usr/bin/env bash
# Digests of what `rectatlas atlas` writes for every shared mesh at its defaults: mesh.obj as it
# is, atlas.json without its timings and memory. Two builds that print the same lines wrote the
# same atlases, so a refactoring that must not change the output is checked by running this
# before and after it and comparing the two (diff).
#   bench/output_digest.sh [CLI] [MESH_DIR]
# CLI defaults to build/release/apps/rectatlas/rectatlas (built first), MESH_DIR to
# ../shared/meshes.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-}
if [[ -z "$cli" ]]; then
  scripts/build.sh release >/dev/null
  cli=build/release/apps/rectatlas/rectatlas
fi
meshes=${2:-../shared/meshes}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for file in "$meshes"/*.obj; do
  name=$(basename "$file" .obj)
  "$cli" -q atlas "$file" -o "$out/$name" >/dev/null
  obj=$(sha256sum <"$out/$name/mesh.obj" | cut -c1-16)
  json=$(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
for key in ("seconds", "memory"):
    j.pop(key, None)
j["input"].pop("file", None)
print(json.dumps(j, sort_keys=True))' "$out/$name/atlas.json" | sha256sum | cut -c1-16)
  echo "$name mesh.obj $obj atlas.json $json"
done
