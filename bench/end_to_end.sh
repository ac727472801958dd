#!/usr/bin/env bash
# What `rectatlas atlas` at its defaults costs from a thousand triangles to a million: the
# built-in creature at several sizes and the two smallest shared meshes. For each, the fastest
# of RUNS runs (default 3; one for a million triangles or more): wall time, the seconds of
# Phase I, Phase II and the packing as atlas.json reports them (of the atlas kept), the rest
# (start-up, reading, `--refine auto`'s other attempt, the pictures, writing), and the peak
# memory. Prints a Markdown table.
#   bench/end_to_end.sh [OUT_DIR]   (default build/end-to-end)
# SIZES (default "1000 10000 100000 1000000") sets the creature's triangle counts. BUILD names a
# build folder to use as it is (default: build/release, built first).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/end-to-end}
mkdir -p "$out"
build=${BUILD:-}
if [[ -z $build ]]; then
  scripts/build.sh release >/dev/null
  build=build/release
fi
cli=$build/apps/rectatlas/rectatlas
read -r -a sizes <<<"${SIZES:-1000 10000 100000 1000000}"
runs=${RUNS:-3}

files=()
for n in "${sizes[@]}"; do
  "$cli" -q demo --triangles "$n" -o "$out/demo-$n" --overwrite >/dev/null
  cp "$out/demo-$n/creature.obj" "$out/creature-$n.obj"
  files+=("$out/creature-$n.obj")
done
files+=(../shared/meshes/spot.obj ../shared/meshes/fandisk.obj)

echo "| mesh | triangles | charts | SE | TE | wall s | Phase I s | Phase II s | pack s | rest s | peak MB |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for file in "${files[@]}"; do
  name=$(basename "$file" .obj)
  dir=$out/$name
  best=
  n=$runs
  if [[ $name == creature-* && ${name#creature-} -ge 1000000 ]]; then n=1; fi
  for ((i = 0; i < n; ++i)); do
    /usr/bin/time -f "%e %M" -o "$out/time" \
      "$cli" -q atlas "$file" -o "$dir.run" --overwrite >/dev/null 2>"$out/stderr"
    read -r wall kb <"$out/time"
    if [[ -z $best ]] || awk -v w="$wall" -v b="$best" 'BEGIN { exit !(w < b) }'; then
      best=$wall
      best_kb=$kb
      rm -rf "$dir"
      mv "$dir.run" "$dir"
    fi
  done
  rm -rf "$dir.run"
  python3 - "$dir/atlas.json" "$name" "$best" "$best_kb" <<'EOF'
import json, sys
path, name, wall, kb = sys.argv[1:]
j = json.load(open(path))
m, s = j["metrics"], j["seconds"]
stages = s["cluster"] + s["parameterize"] + s["pack"]
print(f"| {name} | {j['input']['input']['faces']} | {len(j['charts'])} | "
      f"{m['stretch_efficiency']:.3f} | {m['texture_efficiency']:.3f} | {float(wall):.2f} | "
      f"{s['cluster']:.2f} | {s['parameterize']:.2f} | {s['pack']:.3f} | "
      f"{float(wall) - stages:.2f} | {int(kb) / 1024:.0f} |")
EOF
done
