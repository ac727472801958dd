#!/usr/bin/env bash
# Wall time, the phases and peak memory of `rectatlas demo` on the built-in creature as the mesh
# grows (issue 27): one Markdown row per size. A size is TRIANGLES or TRIANGLES:K, the latter
# the TRIANGLES-triangle creature split K times at its edge midpoints (the same surface, 4^K times
# the triangles).
#   bench/bench_scaling.sh CLI [SIZE ...]   (default sizes 1000000 2000000 1000000:1 2000000:1)
set -euo pipefail
cli=$1
shift
sizes=("$@")
[[ ${#sizes[@]} -gt 0 ]] || sizes=(1000000 2000000 1000000:1 2000000:1)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "| mesh | triangles | charts | SE | PE | TE | wall s | Phase I s | Phase II s | embedding s | peak MB | bytes/triangle |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for size in "${sizes[@]}"; do
  triangles=${size%%:*}
  k=0
  [[ $size == *:* ]] && k=${size##*:}
  /usr/bin/time -f "%e %M" -o "$out/time" "$cli" -q demo --triangles "$triangles" \
    --subdivide "$k" -o "$out/demo" --overwrite >/dev/null
  python3 - "$out" "$triangles" "$k" <<'PY'
import json, sys
out, triangles, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
wall, rss_kb = open(out + "/time").read().split()
a = json.load(open(out + "/demo/atlas.json"))
m, s = a["metrics"], a["seconds"]
faces = a["input"]["faces"]
name = f"demo --triangles {triangles}" + (f" --subdivide {k}" if k else "")
charts = len(a["charts"])
print(f"| `{name}` | {faces} | {charts} | {m['stretch_efficiency']:.3f} | "
      f"{m['packing_efficiency']:.3f} | {m['texture_efficiency']:.3f} | {float(wall):.1f} | "
      f"{s['cluster']:.1f} | {s['parameterize']:.1f} | {s['parameterize_embedding']:.1f} | "
      f"{int(rss_kb) / 1024:.0f} | {int(rss_kb) * 1024 / faces:.0f} |")
PY
done
