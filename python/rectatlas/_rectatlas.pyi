"""Type stubs of the compiled module (python/src). Defaults are those of the C++ options;
python/tests/test_stubs.py checks that they agree with the module."""

from typing import Callable, Dict, Iterator, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Progress = Callable[[str, Optional[float]], None]

class Error(RuntimeError):
    exit_code: int

class UsageError(Error, ValueError): ...
class InputError(Error, ValueError): ...
class MethodError(Error): ...

class Mesh:
    """A mesh as rectatlas reads and repairs it. Unpacks as (vertices, faces)."""

    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.uint32]: ...
    @property
    def source_vertex(self) -> npt.NDArray[np.uint32]: ...
    @property
    def source_face(self) -> npt.NDArray[np.uint32]: ...
    @property
    def report(self) -> dict: ...
    def __iter__(self) -> Iterator[np.ndarray]: ...

class GeometryImage:
    positions: npt.NDArray[np.float32]
    normals: Optional[npt.NDArray[np.float32]]
    mask: npt.NDArray[np.bool_]
    width: int
    height: int

class Field:
    vertices: npt.NDArray[np.float64]
    image: npt.NDArray[np.float32]
    image_b: Optional[npt.NDArray[np.float32]]
    info: dict

class Polygons:
    """A polygon mesh as compressed rows: face f is face_vertices[face_start[f]:face_start[f+1]]."""

    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def face_start(self) -> npt.NDArray[np.uint32]: ...
    @property
    def face_vertices(self) -> npt.NDArray[np.uint32]: ...
    @property
    def quads(self) -> npt.NDArray[np.uint32]: ...
    @property
    def face_chart(self) -> npt.NDArray[np.int64]: ...
    @property
    def corner_texel(self) -> npt.NDArray[np.int32]: ...
    @property
    def normals(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def info(self) -> dict: ...

class Smoothed:
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    def image(self) -> npt.NDArray[np.float32]: ...
    @property
    def info(self) -> dict: ...

class Atlas:
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.uint32]: ...
    @property
    def uv(self) -> npt.NDArray[np.float64]: ...
    @property
    def uv_texels(self) -> npt.NDArray[np.float64]: ...
    @property
    def chart_of_face(self) -> npt.NDArray[np.uint32]: ...
    @property
    def source_face(self) -> npt.NDArray[np.int64]: ...
    @property
    def vertex_source(self) -> npt.NDArray[np.int64]: ...
    @property
    def vertex_face(self) -> npt.NDArray[np.int64]: ...
    @property
    def vertex_barycentric(self) -> npt.NDArray[np.float64]: ...
    @property
    def chart_sizes(self) -> npt.NDArray[np.int64]: ...
    @property
    def chart_placements(self) -> npt.NDArray[np.int64]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def gamma(self) -> float: ...
    @property
    def textures(self) -> list[Tuple[int, int]]: ...
    @property
    def metrics(self) -> dict: ...
    @property
    def borders(self) -> list[dict]: ...
    @property
    def report(self) -> dict: ...
    @property
    def refined(self) -> bool: ...
    @property
    def seconds(self) -> dict: ...
    def geometry_image(self, *, normals: bool = True) -> GeometryImage: ...
    def geodesic_distance(
        self,
        sources: Optional[ArrayLike] = None,
        *,
        points: Optional[ArrayLike] = None,
        exact_rings: int = 4,
        max_distance: float = float("inf"),
    ) -> Field: ...
    def reaction_diffusion(
        self,
        model: Literal["turing", "gray-scott"] = "turing",
        *,
        steps: int = 0,
        dt: float = 0.0,
        length: float = 0.0,
        implicit: bool = False,
        mass_scaling: bool = True,
        seed: int = 1,
        progress: Optional[Progress] = None,
    ) -> Field: ...
    def smooth(
        self,
        *,
        method: Literal["mid-normal", "fleishman"] = "mid-normal",
        iterations: int = 0,
        sigma_spatial: float = 0.0,
        sigma_range: float = 0.0,
        sigma_normal: float = 0.0,
        normal_iterations: int = 4,
        kernel_radius: int = 2,
        progress: Optional[Progress] = None,
    ) -> Smoothed: ...
    def quad_mesh(
        self,
        *,
        stride: int = 1,
        split_ngons: bool = False,
        subdivide: int = 0,
        limit: bool = False,
        smoothed: Optional[Smoothed] = None,
    ) -> Polygons: ...

def read_mesh(path: str, *, weld: Optional[float] = None, strict: bool = False) -> Mesh: ...
def make_atlas(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    resolution: int = 1024,
    texels_per_unit: float = 0.0,
    stretch_bound: float = 2.0,
    chart_size: float = 0.09,
    smoothness_angle: float = 80.0,
    feature_angle: float = 80.0,
    fair_borders: bool = True,
    fair_turn: float = 30.0,
    relaxation: int = 4,
    sweeps: int = 40,
    corner_candidates: int = 2,
    width_search: int = 6,
    gutter: int = 0,
    square: bool = False,
    power_of_two: bool = False,
    allow_rotation: bool = True,
    max_aspect: float = 2.0,
    per_chart_textures: bool = False,
    refine: Union[Literal["auto"], float] = "auto",
    weld: Optional[float] = None,
    strict: bool = False,
    threads: int = 0,
    progress: Optional[Progress] = None,
) -> Atlas: ...
def parametrize(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    resolution: int = 1024,
    texels_per_unit: float = 0.0,
    stretch_bound: float = 2.0,
    chart_size: float = 0.09,
    smoothness_angle: float = 80.0,
    feature_angle: float = 80.0,
    fair_borders: bool = True,
    fair_turn: float = 30.0,
    relaxation: int = 4,
    sweeps: int = 40,
    corner_candidates: int = 2,
    width_search: int = 6,
    gutter: int = 0,
    square: bool = False,
    power_of_two: bool = False,
    allow_rotation: bool = True,
    max_aspect: float = 2.0,
    per_chart_textures: bool = False,
    refine: Union[Literal["auto"], float] = "auto",
    weld: Optional[float] = None,
    strict: bool = False,
    threads: int = 0,
    progress: Optional[Progress] = None,
) -> Tuple[npt.NDArray[np.uint32], npt.NDArray[np.uint32], npt.NDArray[np.float32]]: ...
def read_exr(path: str) -> npt.NDArray[np.float32]: ...

# The batch manifest and summary, for rectatlas.batch (records as manifest JSON lines).
def _batch_read_manifest(path: str) -> Dict[str, str]: ...
def _batch_append_record(path: str, record: str) -> None: ...
def _batch_rewrite_manifest(path: str, records: Sequence[str]) -> None: ...
def _batch_finish(
    manifest: str,
    out_dir: str,
    records: Sequence[str],
    skipped: Sequence[bool],
    seconds: float,
    interrupted: bool,
) -> str: ...
def _batch_summary_text(summary: str) -> str: ...
def _batch_progress_line(
    ok: int, failed: int, remaining: int, finished_now: int, seconds: float
) -> str: ...
