"""The §7 applications from Python: geodesic distance against the sphere's exact great-circle
distance, reaction-diffusion's pattern, and their errors."""

import numpy as np
import pytest

import rectatlas
from conftest import icosphere


def geodesic_error(subdivisions: int, resolution: int) -> float:
    v, f = icosphere(subdivisions)
    atlas = rectatlas.make_atlas(v, f, resolution=resolution)
    d = atlas.geodesic_distance([0])
    exact = np.arccos(np.clip(atlas.vertices @ v[0], -1.0, 1.0))
    far = exact > 0.2
    return float(np.mean(np.abs(d.vertices[far] - exact[far]) / exact[far]))


def test_geodesic_distance_on_the_sphere_converges():
    # The mesh and the texels refined together (the polyhedron's own geodesics differ from the
    # sphere's): measured 1.1%, then 0.32%.
    coarse, fine = geodesic_error(3, 64), geodesic_error(4, 128)
    assert coarse < 0.02
    assert fine < 0.5 * coarse


def test_geodesic_field_and_points(sphere):
    v, f = sphere
    atlas = rectatlas.make_atlas(v, f, resolution=128)
    from_vertex = atlas.geodesic_distance([0])
    from_point = atlas.geodesic_distance(points=v[:1] * 1.1)
    np.testing.assert_allclose(from_point.vertices, from_vertex.vertices, atol=1e-6)
    image = from_vertex.image
    mask = atlas.geometry_image(normals=False).mask
    assert image.shape == mask.shape
    assert np.isfinite(image[mask]).all() and np.isnan(image[~mask]).all()
    assert from_vertex.info["max_distance"] == pytest.approx(np.pi, rel=0.02)
    with pytest.raises(rectatlas.UsageError, match="sources: vertex 9999 is out of range"):
        atlas.geodesic_distance([9999])
    with pytest.raises(rectatlas.UsageError, match="give sources or points"):
        atlas.geodesic_distance()


def test_reaction_diffusion_grows_a_pattern(sphere):
    v, f = sphere
    atlas = rectatlas.make_atlas(v, f, resolution=96)
    seen = []
    spots = atlas.reaction_diffusion("turing", steps=1500, progress=lambda s, x: seen.append(x))
    mask = atlas.geometry_image(normals=False).mask
    a = spots.image[mask]
    assert np.isfinite(a).all() and np.isnan(spots.image[~mask]).all()
    # From a uniform a = 4 to spots (measured: std 1.12 about the mean 4.0).
    assert atlas.reaction_diffusion("turing", steps=1).image[mask].std() < 1e-3
    assert a.std() > 0.2 * abs(a.mean())
    assert spots.info["steps"] == 1500 and seen and seen[-1] == pytest.approx(1.0)
    again = atlas.reaction_diffusion("turing", steps=1500)
    assert np.array_equal(again.image, spots.image, equal_nan=True)
    with pytest.raises(rectatlas.UsageError, match='model: expected "turing" or "gray-scott"'):
        atlas.reaction_diffusion("brusselator")
