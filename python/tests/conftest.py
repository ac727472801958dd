"""Fixtures of the Python tests: the installed package's CLI, the shared meshes beside the
checkout, and small generated meshes."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import rectatlas

SHARED_MESHES = Path(__file__).resolve().parents[2].parent / "shared" / "meshes"


@pytest.fixture(scope="session")
def cli() -> Path:
    """The rectatlas CLI: RECTATLAS_CLI, else the one the package bundles, else PATH's."""
    given = os.environ.get("RECTATLAS_CLI")
    bundled = Path(rectatlas.__file__).parent / "bin" / "rectatlas"
    on_path = shutil.which("rectatlas")
    for candidate in (given, bundled, on_path):
        if candidate and Path(candidate).is_file():
            return Path(candidate)
    pytest.skip("no rectatlas CLI: set RECTATLAS_CLI or install the package")


@pytest.fixture(scope="session")
def shared_meshes() -> Path:
    if not SHARED_MESHES.is_dir():
        pytest.skip(f"{SHARED_MESHES} is missing")
    return SHARED_MESHES


def icosphere(subdivisions: int, radius: float = 1.0):
    """A unit icosahedron subdivided `subdivisions` times, projected onto the sphere."""
    t = (1.0 + 5.0**0.5) / 2.0
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, dtype=float) / np.linalg.norm(p) for p in v]
    faces = f
    for _ in range(subdivisions):
        midpoint = {}

        def middle(a: int, b: int) -> int:
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                midpoint[key] = len(verts) - 1
            return midpoint[key]

        faces = [tri for a, b, c in faces
                 for tri in ((a, middle(a, b), middle(c, a)), (b, middle(b, c), middle(a, b)),
                             (c, middle(c, a), middle(b, c)),
                             (middle(a, b), middle(b, c), middle(c, a)))]
    return radius * np.array(verts), np.array(faces, dtype=np.int64)


@pytest.fixture(scope="session")
def sphere():
    return icosphere(3)
