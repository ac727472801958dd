#!/usr/bin/env bash
# SE of one mesh over several chart-size hints and resolutions: its mean, smallest and largest.
# A single run of a bumpy scan moves by up to ±0.02 under any perturbation (dragon, docs/chart.md),
# so changes to Phase I or II are compared on this spread rather than on one run.
#   bench/se_spread.sh MESH.obj [extra rectatlas atlas options]
# CHART_SIZES (default "0.085 0.09 0.095") and RESOLUTIONS (default "1024 2048") set the grid.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 1 ]] || { echo "usage: bench/se_spread.sh MESH.obj [atlas options]" >&2; exit 2; }
mesh=$1
shift
scripts/build.sh release >/dev/null
cli=build/release/apps/rectatlas/rectatlas
out=build/se-spread
read -r -a sizes <<<"${CHART_SIZES:-0.085 0.09 0.095}"
read -r -a resolutions <<<"${RESOLUTIONS:-1024 2048}"
values=()
for s in "${sizes[@]}"; do
  for r in "${resolutions[@]}"; do
    dir=$out/$(basename "$mesh" .obj)-$s-$r
    "$cli" -q atlas "$mesh" -o "$dir" --overwrite --chart-size "$s" --resolution "$r" "$@" >/dev/null
    se=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['metrics']['stretch_efficiency'], len(d['charts']))" "$dir/atlas.json")
    echo "chart size $s, resolution $r: SE ${se% *}, ${se#* } charts"
    values+=("${se% *}")
  done
done
printf '%s\n' "${values[@]}" | awk '{ s += $1; if (NR == 1 || $1 < lo) lo = $1; if (NR == 1 || $1 > hi) hi = $1 }
  END { printf "SE over %d runs: mean %.4f, smallest %.4f, largest %.4f\n", NR, s / NR, lo, hi }'
