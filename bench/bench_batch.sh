#!/usr/bin/env bash
# What `rectatlas batch` gets through: COUNT meshes (default 200), symbolic links NNN_<mesh>.obj
# cycling through the shared meshes, made four ways, each into a fresh output folder:
#   --jobs 1 (each child --threads 1), --jobs 1 --threads 2, --jobs 2 (children get the cores'
#   share), and the Dask driver (python -m rectatlas.batch) on a LocalCluster of 2 workers.
# Prints the seconds, meshes/s and each run's speed against the first.
#   bench/bench_batch.sh [CLI [MESHES_DIR]]
# CLI (or env RECTATLAS_CLI) defaults to build/release/apps/rectatlas/rectatlas, MESHES_DIR (or
# env MESHES) to ../shared/meshes beside the checkout. COUNT=40 for a quick run; WORK names the
# scratch folder (default: a new one under the temp folder, removed at the end unless KEEP=1);
# PYTHON is the Python with the rectatlas package, dask and distributed for the Dask run
# (default build/venv/bin/python, which scripts/test.sh makes, else python3; the run is left out
# when that Python has no distributed); OPTIONS adds atlas options to every run.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-${RECTATLAS_CLI:-$repo/build/release/apps/rectatlas/rectatlas}}
meshes=${2:-${MESHES:-$repo/../shared/meshes}}
count=${COUNT:-200}
python=${PYTHON:-python3}
[[ -z ${PYTHON:-} && -x $repo/build/venv/bin/python ]] && python=$repo/build/venv/bin/python
read -r -a options <<<"${OPTIONS:-}"
[[ -x $cli ]] || { echo "bench_batch: no rectatlas binary at $cli (build it or pass its path)" >&2; exit 2; }
cli=$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")
names=(spot stanford-bunny fandisk horse feline gargoyle demosthenes-low-res dragon)
for n in "${names[@]}"; do
  [[ -f $meshes/$n.obj ]] || { echo "bench_batch: no $meshes/$n.obj" >&2; exit 2; }
done
meshes=$(cd "$meshes" && pwd)

work=${WORK:-$(mktemp -d "${TMPDIR:-/tmp}/bench_batch.XXXXXX")}
mkdir -p "$work"
[[ ${KEEP:-0} == 1 || -n ${WORK:-} ]] || trap 'rm -rf "$work"' EXIT
rm -rf "$work/in"
mkdir -p "$work/in"
for ((k = 0; k < count; ++k)); do
  n=${names[k % ${#names[@]}]}
  ln -s "$meshes/$n.obj" "$(printf '%s/in/%03d_%s.obj' "$work" "$k" "$n")"
done
echo "$count meshes (links to the ${#names[@]} shared meshes), $(nproc) cores, $cli"

base=""
# Runs one way; $1 its label, then its command line. Prints seconds, meshes/s, the ratio.
measure() {
  local label=$1
  shift
  local t0 t1 seconds rc=0
  t0=$(date +%s.%N)
  "$@" >"$work/last.out" 2>"$work/last.err" || rc=$?
  t1=$(date +%s.%N)
  seconds=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  [[ -z $base ]] && base=$seconds
  local ok
  ok=$(grep -m1 -oE '[0-9]+ ok' "$work/last.out" || echo "? ok")
  awk -v l="$label" -v s="$seconds" -v n="$count" -v b="$base" -v ok="$ok" -v rc="$rc" \
    'BEGIN { printf "%-34s %8.2f s  %6.3f meshes/s  %5.2fx  (%s, exit %s)\n", l, s, n / s, b / s, ok, rc }'
  if ((rc != 0 && rc != 4)); then
    sed 's/^/    /' "$work/last.err" | tail -5 >&2
  fi
}

printf '%-34s %10s  %15s  %6s\n' "run" "wall" "throughput" "vs 1st"
measure "batch --jobs 1 (--threads 1)" "$cli" batch "$work/in" -o "$work/out-j1" -q --jobs 1 \
  --threads 1 "${options[@]}"
measure "batch --jobs 1 --threads 2" "$cli" batch "$work/in" -o "$work/out-j1t2" -q --jobs 1 \
  --threads 2 "${options[@]}"
measure "batch --jobs 2" "$cli" batch "$work/in" -o "$work/out-j2" -q --jobs 2 "${options[@]}"
if "$python" -c 'import distributed, rectatlas.batch' 2>/dev/null; then
  measure "dask driver, 2 local workers" "$python" -m rectatlas.batch "$work/in" \
    -o "$work/out-dask" -q --workers 2 --rectatlas "$cli" \
    "${options[@]}"
else
  echo "dask driver: left out ($python has no distributed; set PYTHON)"
fi
# The mean seconds a mesh took in the first run, by mesh, from its manifest.
echo "seconds per mesh (batch --jobs 1 --threads 1, mean over its copies):"
"$python" - "$work/out-j1/manifest.jsonl" <<'EOF' 2>/dev/null || true
import collections, json, sys
per = collections.defaultdict(list)
for line in open(sys.argv[1]):
    r = json.loads(line)
    per[r["output"].split("_", 1)[-1]].append(r["seconds"])
for name, s in sorted(per.items()):
    print(f"  {name:22s} {sum(s) / len(s):6.2f} s  ({len(s)} copies)")
EOF
