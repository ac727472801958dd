"""rectatlas: rectangular multi-chart geometry images (Carr, Hoberock, Crane and Hart, SGP 2006).

A triangle mesh is cut into quasi-rectangular charts, each mapped onto an exact rectangle of
texels whose borders match texel for texel, packed into one atlas::

    import rectatlas
    mesh = rectatlas.read_mesh("bunny.obj")
    atlas = rectatlas.make_atlas(mesh.vertices, mesh.faces, resolution=1024)
    print(atlas.metrics["texture_efficiency"], atlas.uv.shape)
    image = atlas.geometry_image()          # (H, W, 3) positions and an (H, W) mask

``parametrize(vertices, faces)`` returns ``(vmapping, indices, uvs)`` as xatlas's does. The
batch driver over a Dask cluster is ``python3 -m rectatlas.batch`` (docs/batch.md).
"""

from ._errors import Error, InputError, MethodError, UsageError
from ._rectatlas import (
    Atlas,
    Field,
    GeometryImage,
    Mesh,
    Polygons,
    Smoothed,
    __version__,
    make_atlas,
    parametrize,
    read_exr,
    read_mesh,
)

__all__ = [
    "Atlas",
    "Error",
    "Field",
    "GeometryImage",
    "InputError",
    "Mesh",
    "MethodError",
    "Polygons",
    "Smoothed",
    "UsageError",
    "__version__",
    "make_atlas",
    "parametrize",
    "read_exr",
    "read_mesh",
]
