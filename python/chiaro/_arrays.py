"""Meshes from Python: numpy arrays of any numeric dtype and order, and the
mesh objects of trimesh, PyVista and `chiaro.load_step`, duck-typed (none of
those packages is imported here)."""

from __future__ import annotations

import numpy as np

from . import _chiaro

__all__ = ["Mesh", "as_mesh"]


class Mesh:
    """Indexed triangles with optional per-vertex normals, UVs and linear RGB
    colours, checked once when made (`ValueError` naming the bad item).

    Pickles as its arrays, so a scene holding it can be sent to other
    processes and machines (`chiaro.render_many`)."""

    def __init__(self, vertices, faces, normals=None, uvs=None, colors=None, face_ids=None):
        self.vertices = _points(vertices, "vertices", 3)
        self.faces = _indices(faces, len(self.vertices))
        self.normals = None if normals is None else _points(normals, "normals", 3)
        self.uvs = None if uvs is None else _points(uvs, "uvs", 2)
        self.colors = None if colors is None else _colors(colors)
        self.face_ids = None if face_ids is None else _face_ids(face_ids, len(self.faces))
        self._handle = _chiaro.Mesh(self.vertices, self.faces, self.normals, self.uvs, self.colors, self.face_ids)

    @property
    def vertex_count(self) -> int:
        """How many vertices."""
        return len(self.vertices)

    @property
    def triangle_count(self) -> int:
        """How many triangles."""
        return len(self.faces)

    def __reduce__(self):
        return (Mesh, (self.vertices, self.faces, self.normals, self.uvs, self.colors, self.face_ids))

    def __deepcopy__(self, memo):
        return self  # immutable: scenes share it

    def __repr__(self) -> str:
        return f"chiaro.Mesh({self.vertex_count} vertices, {self.triangle_count} triangles)"


def _numeric(a, name: str) -> np.ndarray:
    try:
        array = np.asarray(a)
    except Exception as e:  # ragged lists and the like
        raise ValueError(f"{name}: not an array of numbers ({e})") from None
    if array.dtype.kind not in "biuf":
        raise ValueError(f"{name}: an array of numbers is needed, not dtype {array.dtype}")
    return array


def _points(a, name: str, width: int) -> np.ndarray:
    """An n×`width` float32 C-ordered array."""
    array = _numeric(a, name)
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{name} must have shape (n, {width}), not {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float32)


def _indices(a, vertex_count: int) -> np.ndarray:
    """An m×3 uint32 array of vertex indices, each in range."""
    array = _numeric(a, "faces")
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"faces must have shape (m, 3) (triangles), not {array.shape}")
    if array.dtype.kind == "f":
        if not np.all(np.isfinite(array)) or not np.all(array == np.round(array)):
            raise ValueError("faces: vertex indices must be whole numbers")
    if array.size and array.min() < 0:
        raise ValueError(f"faces: vertex index {int(array.min())} is negative")
    if array.size and array.max() >= vertex_count:
        raise ValueError(
            f"faces: vertex index {int(array.max())} is out of range (there are {vertex_count} vertices)"
        )
    return np.ascontiguousarray(array, dtype=np.uint32)


def _face_ids(a, triangle_count: int) -> np.ndarray:
    """A uint32 array of one model face id per triangle."""
    array = _numeric(a, "face_ids")
    if array.shape != (triangle_count,):
        raise ValueError(f"face_ids must have shape ({triangle_count},) (one per triangle), not {array.shape}")
    if array.dtype.kind == "f" and not (np.all(np.isfinite(array)) and np.all(array == np.round(array))):
        raise ValueError("face_ids: face ids must be whole numbers")
    if array.size and (array.min() < 0 or array.max() > np.iinfo(np.uint32).max):
        bad = array.min() if array.min() < 0 else array.max()
        raise ValueError(f"face_ids: {bad} is not a face id (whole numbers from 0 to {np.iinfo(np.uint32).max})")
    return np.ascontiguousarray(array, dtype=np.uint32)


def _colors(a) -> np.ndarray:
    """Linear RGB float32: floats as given, 8-bit integers decoded from sRGB
    (what trimesh and PyVista hold); an alpha channel is dropped."""
    array = _numeric(a, "colors")
    if array.ndim != 2 or array.shape[1] not in (3, 4):
        raise ValueError(f"colors must have shape (n, 3) or (n, 4), not {array.shape}")
    rgb = array[:, :3]
    if array.dtype.kind in "iu":
        c = rgb.astype(np.float32) / 255.0
        rgb = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return np.ascontiguousarray(rgb, dtype=np.float32)


def as_mesh(source, faces=None, normals=None, uvs=None, colors=None, face_ids=None) -> tuple[Mesh, bool]:
    """A `Mesh` from arrays, a `Mesh`, a trimesh.Trimesh, a pyvista.PolyData or
    a `chiaro.step.StepMesh`; also whether it brings its own normals."""
    if isinstance(source, Mesh):
        return source, source.normals is not None
    if faces is None and hasattr(source, "vertices") and hasattr(source, "faces"):
        return _from_trimesh_like(source, normals, uvs, colors, face_ids)
    if faces is None and hasattr(source, "points") and hasattr(source, "faces"):
        return _from_pyvista(source, normals, uvs, colors, face_ids)
    if faces is None:
        raise ValueError("add_mesh: give faces with the vertices, or a trimesh / PyVista / chiaro mesh")
    mesh = Mesh(source, faces, normals, uvs, colors, face_ids)
    return mesh, normals is not None


def _from_trimesh_like(m, normals, uvs, colors, face_ids):
    """trimesh.Trimesh (and StepMesh, which has the same attributes, and its
    B-rep `face_ids`)."""
    own = getattr(m, "normals", None) if normals is None else normals
    visual = getattr(m, "visual", None)
    if colors is None and visual is not None and getattr(visual, "kind", None) == "vertex":
        colors = visual.vertex_colors
    if colors is None:
        colors = getattr(m, "colors", None)
    if uvs is None and visual is not None and getattr(visual, "uv", None) is not None:
        uvs = visual.uv
    if face_ids is None:
        face_ids = getattr(m, "face_ids", None)
    mesh = Mesh(m.vertices, m.faces, own, uvs, colors, face_ids)
    return mesh, own is not None


def _from_pyvista(p, normals, uvs, colors, face_ids):
    """pyvista.PolyData: triangulated first where it has other polygons."""
    if hasattr(p, "is_all_triangles") and not p.is_all_triangles:
        p = p.triangulate()
    faces = np.asarray(p.faces).reshape(-1, 4)[:, 1:]
    data = getattr(p, "point_data", {})
    if normals is None and "Normals" in data:
        normals = data["Normals"]
    if uvs is None and getattr(data, "active_texture_coordinates", None) is not None:
        uvs = data.active_texture_coordinates
    mesh = Mesh(p.points, faces, normals, uvs, colors, face_ids)
    return mesh, normals is not None
