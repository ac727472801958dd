"""Bad arrays and files raise the exception of the CLI's exit code, with a clear message, and
never crash the interpreter."""

import re

import numpy as np
import pytest

import rectatlas

V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int64)


@pytest.mark.parametrize("vertices, faces, error, message", [
    (V[:, :2].copy(), F, rectatlas.UsageError, "vertices: expected an (n, 3) array, got shape (4, 2)"),
    (V.ravel(), F, rectatlas.UsageError, "vertices: expected an (n, 3) array, got shape (12,)"),
    (V, F.astype(np.float64), rectatlas.UsageError, "faces: expected an integer array, got dtype float64"),
    (V.astype(np.complex128), F, rectatlas.UsageError, "vertices: expected a float32 or float64 array"),
    (V.astype(np.int32), F, rectatlas.UsageError, "vertices: expected a float32 or float64 array"),
    (np.asfortranarray(np.repeat(V, 2, axis=0)), F, rectatlas.UsageError, "not C-contiguous"),
    (V, np.repeat(F, 2, axis=1)[:, ::2], rectatlas.UsageError, "faces: the array is not C-contiguous"),
    (np.zeros((0, 3)), F, rectatlas.InputError, "no vertices"),
    (V, np.zeros((0, 3), dtype=np.int32), rectatlas.InputError, "no faces"),
    (np.where(np.arange(12).reshape(4, 3) == 4, np.nan, V), F, rectatlas.InputError,
     "vertex 1: coordinate (1, nan, 0) is not finite"),
    (V, np.where(F == 3, 7, F), rectatlas.InputError,
     "face 1: corner 2: vertex index 7 is out of range (4 vertices)"),
    (V, np.where(F == 3, -1, F), rectatlas.InputError, "vertex index -1 is out of range"),
    ("not an array", F, rectatlas.UsageError, "vertices: expected a float32 or float64 array"),
])
def test_bad_arrays(vertices, faces, error, message):
    with pytest.raises(error) as raised:
        rectatlas.make_atlas(vertices, faces)
    assert message in str(raised.value)
    assert "\n" not in str(raised.value)
    with pytest.raises(error):
        rectatlas.parametrize(vertices, faces)


def test_exceptions_mirror_the_exit_codes():
    assert rectatlas.UsageError.exit_code == 2 and issubclass(rectatlas.UsageError, ValueError)
    assert rectatlas.InputError.exit_code == 3 and issubclass(rectatlas.InputError, ValueError)
    assert rectatlas.MethodError.exit_code == 4
    for e in (rectatlas.UsageError, rectatlas.InputError, rectatlas.MethodError):
        assert issubclass(e, rectatlas.Error)


@pytest.mark.parametrize("options, message", [
    ({"resolution": 1}, "resolution: 1 is not in [2, 65536]"),
    ({"refine": "sometimes"}, 'refine: expected "auto" or a number in [0, 100]'),
    ({"refine": -1.0}, "refine: -1 is not in [0, 100]"),
    ({"weld": 2.0}, "weld: the tolerance must be in [0, 1]"),
    ({"max_aspect": 0.5}, "max_aspect: 0.5 is not in [1, 1000000]"),
])
def test_bad_options(options, message):
    with pytest.raises(rectatlas.UsageError, match=re.escape(message)):
        rectatlas.make_atlas(V, F, **options)


def test_a_list_of_lists_is_converted():
    atlas = rectatlas.make_atlas(V.tolist(), F.tolist(), resolution=32)
    assert len(atlas.chart_sizes) >= 1


def test_strict_refuses_a_repair():
    duplicate = np.vstack([F, F[:1]])
    with pytest.raises(rectatlas.InputError, match="duplicate"):
        rectatlas.make_atlas(V, duplicate, strict=True)
    assert rectatlas.make_atlas(V, duplicate, resolution=32).report["input"]["repairs"]["faces_removed"] == 1


def test_bad_files(tmp_path):
    with pytest.raises(rectatlas.InputError, match="missing.obj"):
        rectatlas.read_mesh(str(tmp_path / "missing.obj"))
    truncated = tmp_path / "truncated.obj"
    truncated.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 ")
    with pytest.raises(rectatlas.InputError, match=r"truncated.obj:4"):
        rectatlas.read_mesh(str(truncated))
    out_of_range = tmp_path / "range.obj"
    out_of_range.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(rectatlas.InputError, match=r"range.obj:4"):
        rectatlas.read_mesh(str(out_of_range))
    with pytest.raises(rectatlas.InputError, match="not.exr"):
        rectatlas.read_exr(str(tmp_path / "not.exr"))
