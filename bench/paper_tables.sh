#!/usr/bin/env bash
# Runs `rectatlas atlas` on every shared mesh and writes the table of the paper's Tables 1–2
# (tris, charts, SE, PE, TE, seconds and rates per stage, wall time and peak memory) into
# BENCHMARKS.md, between the paper-tables markers, beside the paper's figures.
#   bench/paper_tables.sh [extra rectatlas atlas options, e.g. --resolution 2048]
# Each mesh runs RUNS times (default 3) and the fastest run is reported: the outputs do not
# change between runs, and on a shared machine the slower runs measure the neighbours.
# With extra options the table goes between markers of its own that name them, so the default
# table stays. BUILD names a build folder to use as it is (default: build/release, built first).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-}
if [[ -z $build ]]; then
  scripts/build.sh release >/dev/null
  build=build/release
fi
cli=$build/apps/rectatlas/rectatlas
out=build/paper-tables
meshes=(stanford-bunny horse gargoyle feline dragon demosthenes-low-res fandisk spot)
args=()
runs=${RUNS:-3}
for m in "${meshes[@]}"; do
  file=../shared/meshes/$m.obj
  best=
  for ((i = 0; i < runs; ++i)); do
    start=$(date +%s.%N)
    "$cli" -q atlas "$file" -o "$out/$m.run" --overwrite "$@" >/dev/null || echo "paper_tables: $m failed" >&2
    end=$(date +%s.%N)
    wall=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
    if [[ -z $best ]] || awk -v w="$wall" -v b="$best" 'BEGIN { exit !(w < b) }'; then
      best=$wall
      rm -rf "$out/$m"
      mv "$out/$m.run" "$out/$m"
    fi
  done
  rm -rf "$out/$m.run"
  args+=("$file" "$out/$m" "$best")
  echo "paper_tables: $m done" >&2
done
table=$("$build/bench/paper_tables" "${args[@]}")
if ((runs == 1)); then fastest="one run"; else fastest="the fastest of $runs runs (the outputs are the same in each)"; fi
header="Measured $(date -u +%Y-%m-%d) on $(nproc) cores with \`${RUNS:+RUNS=$RUNS }bench/paper_tables.sh${*:+ $*}\` (\`rectatlas atlas\` at its defaults${*:+ but $*}; they include \`--resolution 1024\` and \`--refine auto\`); paper rows from its Tables 1–2 (2.0 GHz Athlon, its own gargoyle, feline and dragon). Every figure is from $fastest. End to end is the wall time of \`rectatlas atlas\`, reading the file to writing the pictures; peak memory is the process's peak RSS when atlas.json is written."
tag=paper-tables
if [[ $# -gt 0 ]]; then
  options="$*"
  tag+=" ${options//--/}"
fi
begin="<!-- $tag:begin -->"
finish="<!-- $tag:end -->"
if ! grep -qxF "$begin" BENCHMARKS.md; then
  printf '\n## The paper'"'"'s Tables 1–2, end to end%s\n\n%s\n%s\n' "${*:+ ($*)}" "$begin" "$finish" >> BENCHMARKS.md
fi
tmp=$(mktemp)
BODY="$header"$'\n\n'"$table" awk -v b="$begin" -v e="$finish" '
  $0 == b { print; print ENVIRON["BODY"]; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }' BENCHMARKS.md > "$tmp"
cat "$tmp" > BENCHMARKS.md
rm "$tmp"
echo "$table"
