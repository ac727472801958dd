#!/usr/bin/env bash
# Valid but unusual meshes through `rectatlas atlas` at its defaults: what each costs (CPU
# seconds, wall seconds, peak memory) and what it gets (charts, SE, TE, atlas size). The meshes
# are generated here: flat discs fanned from their centre, one 255-sided polygon as a single PLY
# face, one needle triangle 1e7 times longer than wide; then coarse meshes (a 12-triangle box,
# cylinders of one row with fanned caps, UV spheres) and narrow ones (strips one and four quads
# wide, a thin six-sided tube). Prints a Markdown table; its last column is the atlas of the
# mesh as it is (`--refine 0`), to show what `--refine auto`, the default, makes of it.
#   bench/hard_inputs.sh [OUT_DIR]   (default build/hard-inputs)
# BUILD names a build folder to use as it is (default: build/release, built first).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/hard-inputs}
mkdir -p "$out"
build=${BUILD:-}
if [[ -z $build ]]; then
  scripts/build.sh release >/dev/null
  build=build/release
fi
cli=$build/apps/rectatlas/rectatlas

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
grid() {  # grid NX NY LX LY FILE: a flat LX × LY sheet of NX × NY quads, two triangles each
  awk -v nx="$1" -v ny="$2" -v lx="$3" -v ly="$4" 'BEGIN {
    for (j = 0; j <= ny; ++j) for (i = 0; i <= nx; ++i) printf "v %.17g %.17g 0\n", lx * i / nx, ly * j / ny;
    for (j = 0; j < ny; ++j) for (i = 0; i < nx; ++i) { a = j * (nx + 1) + i + 1; b = a + 1; c = a + nx + 1; d = c + 1;
      printf "f %d %d %d\nf %d %d %d\n", a, b, d, a, d, c } }' >"$5"
}
cylinder() {  # cylinder SIDES ROWS LENGTH RADIUS CAPS FILE: along z, caps (1 or 0) fanned from their centres
  awk -v n="$1" -v rows="$2" -v len="$3" -v r="$4" -v caps="$5" 'BEGIN { pi = atan2(0, -1);
    for (k = 0; k <= rows; ++k) for (i = 0; i < n; ++i)
      printf "v %.17g %.17g %.17g\n", r * cos(2 * pi * i / n), r * sin(2 * pi * i / n), len * k / rows;
    for (k = 0; k < rows; ++k) for (i = 0; i < n; ++i) { a = k * n + i + 1; b = k * n + (i + 1) % n + 1;
      printf "f %d %d %d\nf %d %d %d\n", a, b, b + n, a, b + n, a + n }
    if (caps) { low = (rows + 1) * n + 1; high = low + 1; top = rows * n;
      printf "v 0 0 0\nv 0 0 %.17g\n", len;
      for (i = 0; i < n; ++i) printf "f %d %d %d\nf %d %d %d\n", low, (i + 1) % n + 1, i + 1,
        high, top + i + 1, top + (i + 1) % n + 1 } }' >"$6"
}
sphere() {  # sphere NLON NLAT FILE: a unit UV sphere, fans at the poles
  awk -v n="$1" -v m="$2" 'BEGIN { pi = atan2(0, -1); print "v 0 0 1";
    for (k = 1; k < m; ++k) for (i = 0; i < n; ++i) { t = pi * k / m; p = 2 * pi * i / n;
      printf "v %.17g %.17g %.17g\n", sin(t) * cos(p), sin(t) * sin(p), cos(t) }
    print "v 0 0 -1"; south = (m - 1) * n + 2;
    for (i = 0; i < n; ++i) printf "f 1 %d %d\n", i + 2, (i + 1) % n + 2;
    for (k = 1; k < m - 1; ++k) for (i = 0; i < n; ++i) { a = (k - 1) * n + i + 2; b = (k - 1) * n + (i + 1) % n + 2;
      printf "f %d %d %d\nf %d %d %d\n", a, a + n, b + n, a, b + n, b }
    for (i = 0; i < n; ++i) printf "f %d %d %d\n", south, south - n + (i + 1) % n, south - n + i }' >"$3"
}
fan 1000 "$out/fan1000.obj"
fan 2000 "$out/fan2000.obj"
fan 20000 "$out/fan20000.obj"
polygon 255 "$out/polygon255.ply"
printf 'v 0 0 0\nv 1 0 0\nv 0.5 1e-07 0\nf 1 2 3\n' >"$out/needle.obj"
printf 'v 0 0 0\nv 10 0 0\nv 10 1 0\nv 0 1 0\nv 0 0 1\nv 10 0 1\nv 10 1 1\nv 0 1 1
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n' >"$out/box10x1x1.obj"
cylinder 16 1 2 1 1 "$out/cylinder16.obj"
cylinder 64 1 3 1 1 "$out/cylinder64.obj"
sphere 16 8 "$out/sphere16x8.obj"
sphere 32 16 "$out/sphere32x16.obj"
grid 2000 1 20 0.01 "$out/strip2000x1.obj"
grid 1000 4 10 0.04 "$out/strip1000x4.obj"
cylinder 6 2000 20 0.05 0 "$out/tube6.obj"

echo "| mesh | triangles | charts | SE | TE | atlas | CPU s | wall s | peak MB | \`--refine 0\`: charts, SE |"
echo "|---|---:|---:|---:|---:|---|---:|---:|---:|---|"
for mesh in fan1000.obj fan2000.obj fan20000.obj polygon255.ply needle.obj box10x1x1.obj cylinder16.obj \
  cylinder64.obj sphere16x8.obj sphere32x16.obj strip2000x1.obj strip1000x4.obj tube6.obj; do
  dir=$out/${mesh%.*}
  /usr/bin/time -f "%U %S %e %M" -o "$out/time" \
    "$cli" -q atlas "$out/$mesh" -o "$dir" --overwrite >/dev/null 2>"$out/stderr"
  read -r user sys wall kb <"$out/time"
  "$cli" -q atlas "$out/$mesh" -o "$dir-unrefined" --overwrite --refine 0 >/dev/null 2>"$out/stderr"
  python3 - "$dir/atlas.json" "$dir-unrefined/atlas.json" "$mesh" "$user" "$sys" "$wall" "$kb" <<'EOF'
import json, sys
path, unrefined, mesh, user, sys_s, wall, kb = sys.argv[1:]
j = json.load(open(path))
u = json.load(open(unrefined))
m = j["metrics"]
print(f"| {mesh} | {j['input']['input']['faces']} | {len(j['charts'])} | "
      f"{m['stretch_efficiency']:.3f} | {m['texture_efficiency']:.3f} | "
      f"{j['width']}x{j['height']} | {float(user) + float(sys_s):.2f} | {float(wall):.2f} | "
      f"{int(kb) / 1024:.0f} | {len(u['charts'])}, {u['metrics']['stretch_efficiency']:.3f} |")
EOF
done
