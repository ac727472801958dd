#!/usr/bin/env bash
# Valid but unusual meshes through `rectatlas atlas` at its defaults: what each costs (CPU
# seconds, wall seconds, peak memory) and what it gets (charts, SE, TE, atlas size). The meshes
# are generated here: flat discs fanned from their centre, one 255-sided polygon as a single PLY
# face, one needle triangle 1e7 times longer than wide. Prints a Markdown table.
#   bench/hard_inputs.sh [OUT_DIR]   (default build/hard-inputs)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/hard-inputs}
mkdir -p "$out"
scripts/build.sh release >/dev/null
cli=build/release/apps/rectatlas/rectatlas

fan() {  # fan N FILE: a unit disc of N triangles around its centre
  awk -v n="$1" 'BEGIN { pi = atan2(0, -1); print "v 0 0 0";
    for (i = 0; i < n; ++i) printf "v %.17g %.17g 0\n", cos(2 * pi * i / n), sin(2 * pi * i / n);
    for (i = 0; i < n; ++i) printf "f 1 %d %d\n", i + 2, (i + 1) % n + 2 }' >"$2"
}
polygon() {  # polygon N FILE: a regular N-gon as one PLY face
  awk -v n="$1" 'BEGIN { pi = atan2(0, -1); print "ply\nformat ascii 1.0";
    printf "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n", n;
    print "element face 1\nproperty list uchar int vertex_indices\nend_header";
    for (i = 0; i < n; ++i) printf "%.17g %.17g 0\n", cos(2 * pi * i / n), sin(2 * pi * i / n);
    printf "%d", n; for (i = 0; i < n; ++i) printf " %d", i; print "" }' >"$2"
}
fan 1000 "$out/fan1000.obj"
fan 2000 "$out/fan2000.obj"
fan 20000 "$out/fan20000.obj"
polygon 255 "$out/polygon255.ply"
printf 'v 0 0 0\nv 1 0 0\nv 0.5 1e-07 0\nf 1 2 3\n' >"$out/needle.obj"

echo "| mesh | triangles | charts | SE | TE | atlas | CPU s | wall s | peak MB |"
echo "|---|---:|---:|---:|---:|---|---:|---:|---:|"
for mesh in fan1000.obj fan2000.obj fan20000.obj polygon255.ply needle.obj; do
  dir=$out/${mesh%.*}
  /usr/bin/time -f "%U %S %e %M" -o "$out/time" \
    "$cli" -q atlas "$out/$mesh" -o "$dir" --overwrite >/dev/null 2>"$out/stderr"
  read -r user sys wall kb <"$out/time"
  python3 - "$dir/atlas.json" "$mesh" "$user" "$sys" "$wall" "$kb" <<'EOF'
import json, sys
path, mesh, user, sys_s, wall, kb = sys.argv[1:]
j = json.load(open(path))
m = j["metrics"]
print(f"| {mesh} | {j['input']['input']['faces']} | {len(j['charts'])} | "
      f"{m['stretch_efficiency']:.3f} | {m['texture_efficiency']:.3f} | "
      f"{j['width']}x{j['height']} | {float(user) + float(sys_s):.2f} | {float(wall):.2f} | "
      f"{int(kb) / 1024:.0f} |")
EOF
done
