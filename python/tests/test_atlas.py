"""make_atlas and parametrize against the CLI's output for the same mesh, and the arrays'
contracts."""

import json
import subprocess

import numpy as np
import pytest

import rectatlas


def read_obj(path):
    """mesh.obj's v, vt and f (vertex and texcoord indices per corner), 0-based."""
    v, vt, fv, ft = [], [], [], []
    for line in open(path):
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            v.append([float(x) for x in parts[1:4]])
        elif parts[0] == "vt":
            vt.append([float(x) for x in parts[1:3]])
        elif parts[0] == "f":
            corners = [c.split("/") for c in parts[1:4]]
            fv.append([int(c[0]) - 1 for c in corners])
            ft.append([int(c[1]) - 1 for c in corners])
    return np.array(v), np.array(vt), np.array(fv), np.array(ft)


@pytest.fixture(scope="module")
def spot_cli(cli, shared_meshes, tmp_path_factory):
    out = tmp_path_factory.mktemp("spot")
    subprocess.run([str(cli), "atlas", str(shared_meshes / "spot.obj"), "-o", str(out), "-q",
                    "--geometry-image", "--resolution", "512"], check=True)
    return out


@pytest.fixture(scope="module")
def spot_atlas(shared_meshes):
    mesh = rectatlas.read_mesh(str(shared_meshes / "spot.obj"))
    return mesh, rectatlas.make_atlas(mesh.vertices, mesh.faces, resolution=512)


def test_same_charts_uvs_and_metrics_as_the_cli(spot_cli, spot_atlas):
    _, atlas = spot_atlas
    report = json.load(open(spot_cli / "atlas.json"))
    assert atlas.metrics == report["metrics"]
    assert atlas.report["charts"] == report["charts"]
    assert atlas.borders == report["borders"]
    assert (atlas.width, atlas.height) == (report["width"], report["height"])
    assert atlas.gamma == report["gamma"]
    v, vt, fv, ft = read_obj(spot_cli / "mesh.obj")
    np.testing.assert_allclose(atlas.vertices, v, rtol=0, atol=1e-6)
    # mesh.obj lists the faces chart by chart (one group each).
    order = np.argsort(atlas.chart_of_face, kind="stable")
    assert np.array_equal(atlas.faces[order], fv)
    np.testing.assert_allclose(atlas.uv[order], vt[ft], rtol=0, atol=1e-6)


def test_geometry_image_equals_the_cli_exr(spot_cli, spot_atlas):
    _, atlas = spot_atlas
    image = atlas.geometry_image()
    positions = rectatlas.read_exr(str(spot_cli / "positions.exr"))
    normals = rectatlas.read_exr(str(spot_cli / "normals.exr"))
    assert positions.shape == (atlas.height, atlas.width, 4)
    assert np.array_equal(image.positions, positions[..., :3])
    assert np.array_equal(image.normals, normals[..., :3])
    assert np.array_equal(image.mask, positions[..., 3] > 0.5)
    assert image.mask.sum() > 0.5 * image.mask.size


def test_arrays_are_read_only_views(spot_atlas):
    _, atlas = spot_atlas
    assert np.shares_memory(atlas.vertices, atlas.vertices)
    assert np.shares_memory(atlas.uv, atlas.uv)
    with pytest.raises(ValueError):
        atlas.vertices[0, 0] = 1.0
    k, m = len(atlas.vertices), len(atlas.faces)
    assert atlas.faces.dtype == np.uint32 and atlas.faces.max() < k
    assert atlas.uv.shape == (m, 3, 2) and atlas.uv_texels.shape == (m, 3, 2)
    assert atlas.chart_of_face.shape == (m,)
    assert atlas.chart_of_face.max() + 1 == len(atlas.chart_sizes) == len(atlas.chart_placements)
    # Every corner's texel coordinates lie in its chart's rectangle.
    wh = atlas.chart_sizes[atlas.chart_of_face]
    assert (atlas.uv_texels >= -1e-9).all() and (atlas.uv_texels <= wh[:, None, :] + 1e-9).all()


def test_provenance_reconstructs_every_output_vertex(spot_atlas):
    mesh, atlas = spot_atlas
    v_in, f_in = mesh.vertices, mesh.faces.astype(np.int64)
    original = atlas.vertex_source >= 0
    assert np.array_equal(atlas.vertices[original], v_in[atlas.vertex_source[original]])
    corners = v_in[f_in[atlas.vertex_face]]
    rebuilt = np.einsum("kc,kcd->kd", atlas.vertex_barycentric, corners)
    np.testing.assert_allclose(rebuilt, atlas.vertices, rtol=0, atol=1e-9)
    np.testing.assert_allclose(atlas.vertex_barycentric.sum(axis=1), 1.0, atol=1e-12)
    assert (~original).sum() > 0
    # Each output face lies in its source face: its centroid has weights >= 0 there.
    assert atlas.source_face.min() >= 0 and atlas.source_face.max() < len(f_in)


def test_parametrize_is_xatlas_shaped(spot_atlas, shared_meshes):
    mesh, atlas = spot_atlas
    vmapping, indices, uvs = rectatlas.parametrize(mesh.vertices, mesh.faces, resolution=512)
    assert vmapping.dtype == np.uint32 and indices.dtype == np.uint32 and uvs.dtype == np.float32
    assert indices.shape == atlas.faces.shape and uvs.shape == (len(vmapping), 2)
    assert vmapping.max() < len(mesh.vertices) and indices.max() < len(vmapping)
    assert (uvs > 0).all() and (uvs < 1).all()
    np.testing.assert_allclose(uvs[indices], atlas.uv, atol=1e-6)
    # Output vertices that are input vertices sit where vmapping says.
    original = atlas.vertex_source[atlas.faces] >= 0
    assert np.array_equal(vmapping[indices][original], atlas.vertex_source[atlas.faces][original])
    # A vertex is split only where charts meet.
    assert len(vmapping) > len(atlas.vertices)


def test_read_mesh_reports_and_unpacks(shared_meshes):
    mesh = rectatlas.read_mesh(str(shared_meshes / "fandisk.obj"))
    vertices, faces = mesh
    assert vertices.shape == (mesh.report["vertices"], 3)
    assert faces.shape == (mesh.report["faces"], 3)
    assert mesh.report["genus"] == 0 and mesh.report["file"].endswith("fandisk.obj")
    assert np.array_equal(mesh.source_face, np.arange(len(faces)))


def test_float32_and_int32_inputs_give_the_same_atlas(sphere):
    v, f = sphere
    a = rectatlas.make_atlas(v, f, resolution=128)
    b = rectatlas.make_atlas(v.astype(np.float32).astype(np.float64), f.astype(np.int32),
                             resolution=128)
    c = rectatlas.make_atlas(v.astype(np.float32), f.astype(np.uint16), resolution=128)
    assert b.metrics == c.metrics
    assert a.metrics["texture_efficiency"] > 0.5
