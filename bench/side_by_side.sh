#!/usr/bin/env bash
# Two builds of `rectatlas atlas` on every shared mesh at its defaults, run in turn (A, B, A, B, …)
# so that the machine's load falls on both alike: the fastest of RUNS runs (default 3) of each,
# wall and user+system CPU seconds, and B's over A's. For showing that a change that must not
# change the output does not change the speed either (bench/output_digest.sh shows the output).
#   bench/side_by_side.sh CLI_A CLI_B [MESH_DIR]   (MESH_DIR default ../shared/meshes)
set -euo pipefail
cd "$(dirname "$0")/.."
a=$1
b=$2
meshes=${3:-../shared/meshes}
runs=${RUNS:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Prints "WALL CPU" of one run.
run() {
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$1" -q atlas "$2" -o "$out/atlas" --overwrite \
    >/dev/null 2>&1
  awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$out/time"
}

echo "| mesh | A wall s | B wall s | B/A | A CPU s | B CPU s | B/A |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for file in "$meshes"/*.obj; do
  best_a="1e9 1e9"
  best_b="1e9 1e9"
  for ((i = 0; i < runs; ++i)); do
    for side in a b; do
      cli=$a
      [[ $side == b ]] && cli=$b
      t=$(run "$cli" "$file")
      if [[ $side == a ]]; then
        best_a=$(printf '%s\n%s\n' "$best_a" "$t" | sort -g | head -1)
      else
        best_b=$(printf '%s\n%s\n' "$best_b" "$t" | sort -g | head -1)
      fi
    done
  done
  read -r wa ca <<<"$best_a"
  read -r wb cb <<<"$best_b"
  awk -v n="$(basename "$file" .obj)" -v wa="$wa" -v wb="$wb" -v ca="$ca" -v cb="$cb" \
    'BEGIN { printf "| %s | %.2f | %.2f | %.3f | %.2f | %.2f | %.3f |\n", n, wa, wb, wb / wa, ca, cb, cb / ca }'
done
