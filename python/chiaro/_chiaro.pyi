"""Type stubs of the extension module `chiaro._chiaro` (the Rust engine's
thin front door; the package's API is in `chiaro`)."""

from typing import Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str
DEMO_SCENE_TOML: str

class ChiaroError(ValueError):
    """A scene, model, mesh or frame chiaro refuses; the message is the engine's one line."""

class Mesh:
    """Indexed triangles, checked once; shared by every scene that uses it."""

    def __init__(
        self,
        positions: npt.NDArray[np.float32],
        triangles: npt.NDArray[np.uint32],
        normals: Optional[npt.NDArray[np.float32]] = None,
        uvs: Optional[npt.NDArray[np.float32]] = None,
        colors: Optional[npt.NDArray[np.float32]] = None,
        face_ids: Optional[npt.NDArray[np.uint32]] = None,
    ) -> None: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...

class Engine:
    """A renderer of one scene (JSON text in the scene format, meshes by object index)."""

    def __init__(
        self, json: str, base_dir: str, origin: str, meshes: Sequence[tuple[int, Mesh]], threads: Optional[int] = None
    ) -> None: ...
    def update(self, json: str, base_dir: str, origin: str, meshes: Sequence[tuple[int, Mesh]]) -> None: ...
    def set_threads(self, threads: int) -> None: ...
    def render(self, names: Sequence[str]) -> tuple[int, int, npt.NDArray[np.uint8], dict[str, np.ndarray]]: ...
    def render_svg(self) -> str: ...
    @property
    def triangle_count(self) -> int: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def bounds(self) -> Optional[tuple[tuple[float, float, float], tuple[float, float, float]]]: ...

def normalize(text: str, format: str, base_dir: str, origin: str) -> str: ...
def load(path: str) -> str: ...
def to_toml(json: str, base_dir: str, origin: str, meshes: Sequence[tuple[int, Mesh]]) -> str: ...
def check(json: str, base_dir: str, origin: str, meshes: Sequence[tuple[int, Mesh]]) -> None: ...
def png_bytes(pixels: npt.NDArray[np.uint8], width: int, height: int) -> bytes: ...
def run_command_line(
    args: Sequence[str],
    read_part: Callable[[str], tuple[npt.NDArray[np.float32], npt.NDArray[np.uint32], npt.NDArray[np.float32], npt.NDArray[np.uint32]]],
) -> int: ...
