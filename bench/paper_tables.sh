#!/usr/bin/env bash
# Runs `rectatlas atlas` on every shared mesh and writes the table of the paper's Tables 1–2
# (tris, charts, SE, PE, TE, seconds and rates per stage, wall time and peak memory) into
# BENCHMARKS.md, between the paper-tables markers, beside the paper's figures.
#   bench/paper_tables.sh [extra rectatlas atlas options, e.g. --resolution 2048]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release >/dev/null
cli=build/release/apps/rectatlas/rectatlas
out=build/paper-tables
meshes=(stanford-bunny horse gargoyle feline dragon demosthenes-low-res fandisk spot)
args=()
for m in "${meshes[@]}"; do
  file=../shared/meshes/$m.obj
  start=$(date +%s.%N)
  "$cli" -q atlas "$file" -o "$out/$m" --overwrite "$@" >/dev/null || echo "paper_tables: $m failed" >&2
  end=$(date +%s.%N)
  args+=("$file" "$out/$m" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')")
  echo "paper_tables: $m done" >&2
done
table=$(build/release/bench/paper_tables "${args[@]}")
header="Measured $(date -u +%Y-%m-%d) on $(nproc) cores with \`bench/paper_tables.sh${*:+ $*}\` (default options: \`--resolution 1024\`); paper rows from its Tables 1–2 (2.0 GHz Athlon, its own gargoyle, feline and dragon). End to end is the wall time of \`rectatlas atlas\`, reading the file to writing the pictures; peak memory is the process's peak RSS when atlas.json is written."
begin='<!-- paper-tables:begin -->'
finish='<!-- paper-tables:end -->'
if ! grep -q "$begin" BENCHMARKS.md; then
  printf '\n## The paper'"'"'s Tables 1–2, end to end\n\n%s\n%s\n' "$begin" "$finish" >> BENCHMARKS.md
fi
tmp=$(mktemp)
BODY="$header"$'\n\n'"$table" awk -v b="$begin" -v e="$finish" '
  $0 == b { print; print ENVIRON["BODY"]; skip = 1; next }
  $0 == e { skip = 0 }
  !skip { print }' BENCHMARKS.md > "$tmp"
mv "$tmp" BENCHMARKS.md
echo "$table"
