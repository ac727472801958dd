#!/usr/bin/env python3
"""The Python binding's overhead: rectatlas.make_atlas() from numpy arrays against the C++
make_atlas() it calls (timed inside the call, Atlas.seconds["make_atlas"]), and parametrize().

    python3 bench/bench_python.py [MESH] [--runs N] [--threads T]

MESH defaults to the shared gargoyle (100K triangles). Overhead = (wall − C++) / C++, the
fastest of N runs each. Run with the interpreter the package is installed for (scripts/test.sh
makes build/venv).
"""

import argparse
import time
from pathlib import Path

import rectatlas

DEFAULT = Path(__file__).resolve().parents[1].parent / "shared" / "meshes" / "gargoyle.obj"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=str(DEFAULT))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--threads", type=int, default=0)
    args = parser.parse_args()
    mesh = rectatlas.read_mesh(args.mesh)
    v, f = mesh.vertices.copy(), mesh.faces.astype("int64")
    best = None
    for _ in range(args.runs):
        start = time.perf_counter()
        atlas = rectatlas.make_atlas(v, f, threads=args.threads)
        arrays = (atlas.vertices, atlas.faces, atlas.uv, atlas.chart_of_face, atlas.metrics)
        wall = time.perf_counter() - start
        cpp = atlas.seconds["make_atlas"]
        if best is None or wall < best[0]:
            best = (wall, cpp, len(arrays))
        start = time.perf_counter()
        rectatlas.parametrize(v, f, threads=args.threads)
        param = time.perf_counter() - start
    wall, cpp, _ = best
    print(f"{Path(args.mesh).name}: {len(f)} triangles, {args.runs} runs, threads {args.threads}")
    print(f"  make_atlas from numpy: {wall:.3f} s, of which the C++ make_atlas {cpp:.3f} s: "
          f"overhead {100 * (wall - cpp) / cpp:.2f}%")
    print(f"  parametrize (last run): {param:.3f} s, {100 * (param - cpp) / cpp:.2f}% over the "
          f"fastest C++ call")


if __name__ == "__main__":
    main()
