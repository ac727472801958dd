"""Atlas.quad_mesh and Atlas.smooth: the quad mesh's topology and geometry on a sphere, its
Catmull-Clark refinement, and smoothing that takes noise off a sphere."""

import numpy as np
import pytest

import rectatlas
from conftest import icosphere


def euler_characteristic(polygons) -> int:
    start, corners = polygons.face_start.astype(np.int64), polygons.face_vertices.astype(np.int64)
    edges = set()
    for f in range(len(start) - 1):
        face = corners[start[f]:start[f + 1]]
        for a, b in zip(face, np.roll(face, -1)):
            edges.add((min(a, b), max(a, b)))
    return len(polygons.vertices) - len(edges) + (len(start) - 1)


@pytest.fixture(scope="module")
def sphere_atlas(sphere):
    return rectatlas.make_atlas(*sphere, resolution=64)


def test_quad_mesh_of_a_sphere(sphere_atlas):
    quads = sphere_atlas.quad_mesh()
    assert euler_characteristic(quads) == 2
    radius = np.linalg.norm(quads.vertices, axis=1)
    assert radius.max() <= 1 + 1e-9 and radius.min() > 0.97
    sizes = np.diff(quads.face_start.astype(np.int64))
    assert (sizes >= 4).all() and (sizes == 4).mean() > 0.9
    assert quads.info["faces_by_size"]["4"] == (sizes == 4).sum()
    assert len(quads.face_chart) == len(sizes) and len(quads.corner_texel) == sizes.sum()
    # Texel cells are quads; the paper's n-gons have 2n vertices (valence 2 makes a quad too).
    assert (sizes[quads.face_chart >= 0] == 4).all()
    ngons = sum(quads.info["ngons_by_valence"].values())
    assert (quads.face_chart == -1).sum() == ngons > 0
    if (sizes != 4).any():
        with pytest.raises(rectatlas.UsageError, match="read face_start and face_vertices"):
            quads.quads
    split = sphere_atlas.quad_mesh(split_ngons=True)
    assert split.quads.shape == (len(split.face_start) - 1, 4)
    assert euler_characteristic(split) == 2


def test_catmull_clark_limit(sphere_atlas):
    base = sphere_atlas.quad_mesh(split_ngons=True)
    refined = sphere_atlas.quad_mesh(split_ngons=True, subdivide=1, limit=True)
    assert refined.quads.shape[0] == 4 * base.quads.shape[0]
    assert euler_characteristic(refined) == 2
    n = refined.normals
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-9)
    radial = refined.vertices / np.linalg.norm(refined.vertices, axis=1, keepdims=True)
    assert np.einsum("ij,ij->i", n, radial).min() > 0.99
    assert sphere_atlas.quad_mesh(split_ngons=True, subdivide=1).normals is None
    with pytest.raises(rectatlas.UsageError, match="subdivide: 7 is not in"):
        sphere_atlas.quad_mesh(subdivide=7)


def test_smoothing_takes_noise_off_a_sphere():
    v, f = icosphere(4)
    rng = np.random.default_rng(7)
    noisy = v * (1 + 0.01 * rng.standard_normal((len(v), 1)))
    atlas = rectatlas.make_atlas(noisy, f, resolution=256)
    before = np.std(np.linalg.norm(atlas.vertices, axis=1))
    smoothed = atlas.smooth(iterations=10)
    after = np.std(np.linalg.norm(smoothed.vertices, axis=1))
    # Measured: the radius's spread falls from 0.0094 to 0.0050.
    assert after < 0.6 * before
    assert smoothed.info["iterations"] == 10 and smoothed.info["mean_move"] > 0
    image = smoothed.image()
    mask = atlas.geometry_image(normals=False).mask
    assert np.isfinite(image[mask]).all() and np.isnan(image[~mask]).all()
    quads = atlas.quad_mesh(smoothed=smoothed, split_ngons=True)
    assert np.std(np.linalg.norm(quads.vertices, axis=1)) < 0.6 * before
    with pytest.raises(rectatlas.UsageError, match='method: expected "mid-normal" or "fleishman"'):
        atlas.smooth(method="laplace")
