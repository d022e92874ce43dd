"""`Scene` and `Renderer`: a scene in the scene format, held as its tables
(every key, defaults included) and rendered by the Rust engine."""

from __future__ import annotations

import copy
import json
import os

from . import _chiaro
from ._arrays import Mesh, as_mesh
from ._image import Image
from ._tables import Table, TableList, TableMap, plain

__all__ = ["Scene", "Renderer"]

_TOP = ("image", "camera", "render", "shadows", "lights", "materials", "objects", "sections")
_LISTS = ("lights", "objects", "sections")
# Hidden keys of an object table: the Python mesh and the object's name.
_MESH, _NAME = "__mesh__", "__name__"
_ARRAY_KEYS = ("positions", "triangles", "vertex_normals", "uvs", "vertex_colors", "face_ids")
# Model files the Python layer reads (through `load_step`) for the engine.
_CAD_EXTENSIONS = (".step", ".stp", ".iges", ".igs")
_cad_meshes: dict = {}
# What an object given as a Python mesh is sent as; the engine then swaps in the mesh.
_PLACEHOLDER = {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]]}
_SHADINGS = ("flat", "gouraud", "phong")
_DEFAULT_EDGES = {"shaded": ("none",), "wireframe": ("all",), "hidden-line": ("feature", "silhouette")}


def _cad_mesh(path: str) -> Mesh:
    """The part at `path` tessellated by `load_step` (default deflections),
    once per version of the file."""
    stat = os.stat(path)
    key = (path, stat.st_mtime_ns, stat.st_size)
    if key not in _cad_meshes:
        from .step import load_step

        _cad_meshes[key] = as_mesh(load_step(path))[0]
    return _cad_meshes[key]


def _edges(value) -> tuple:
    return (value,) if isinstance(value, str) else tuple(value or ())


def _cpos(value):
    """PyVista's camera position (position, focal point, view up) as camera keys."""
    if isinstance(value, (list, tuple)) and len(value) == 3:
        parts = [plain(v) for v in value]
        if all(isinstance(p, list) and len(p) == 3 for p in parts):
            return {"eye": parts[0], "target": parts[1], "up": parts[2], "fit": False}
    return None


class RenderTable(Table):
    """`[render]` settings (`scene.render.shading = "flat"`); called, it renders."""

    __slots__ = ("_framer",)

    def __init__(self, d: dict, owner, framer):
        super().__init__(d, owner)
        object.__setattr__(self, "_framer", framer)

    def __setitem__(self, key: str, value) -> None:
        # `edges` defaults by style (docs/scene-format.md): a style change
        # carries a default `edges` along, as the parser would choose it.
        old = self._d.get("style")
        if key == "style" and _edges(self._d.get("edges")) == _DEFAULT_EDGES.get(old) and value in _DEFAULT_EDGES:
            self._owner._edit(self._d, "edges", list(_DEFAULT_EDGES[value]))
        super().__setitem__(key, value)

    def __call__(self, width=None, height=None, samples=None, passes=None, threads=None) -> Image:
        """Renders a frame: see `Scene.render_image`."""
        return self._framer.render_image(width, height, samples, passes, threads)


class Scene:
    """A scene: `[image]`, `[camera]`, `[render]`, `[shadows]`, `[[lights]]`,
    `[materials.NAME]`, `[[objects]]` and `[[sections]]`, as in the scene
    format, each readable and writable with the same names.

    `Scene()` is empty with every default; `Scene.load(path)`,
    `Scene.from_toml(text)`, `Scene.from_dict(d)` and `Scene.demo()` read one.
    `scene.render()` renders it (a renderer is kept between calls, so
    repeated renders rebuild only what changed)."""

    def __init__(self, _doc=None, _base=None, _origin="python scene"):
        self._doc = _doc if _doc is not None else _normalized("", "toml", os.getcwd(), _origin)
        self._base = _base or os.getcwd()
        self._origin = _origin
        self._version = 0
        self._renderer = None

    # Reading ------------------------------------------------------------
    @classmethod
    def load(cls, path) -> "Scene":
        """Reads a scene file (.toml or .json); relative paths in it are taken
        from its folder, as the `chiaro` command does."""
        path = os.fspath(path)
        base = os.path.dirname(os.path.abspath(path))
        return cls(_filled(json.loads(_chiaro.load(path))), base, path)

    @classmethod
    def from_toml(cls, text: str, base_dir=None, name="python scene") -> "Scene":
        """A scene from TOML text; relative paths from `base_dir` (default: the
        current folder); `name` names it in errors."""
        base = os.path.abspath(base_dir or os.getcwd())
        return cls(_normalized(text, "toml", base, name), base, name)

    @classmethod
    def from_dict(cls, d: dict, base_dir=None, name="python scene") -> "Scene":
        """A scene from a dict with the keys of the scene format."""
        base = os.path.abspath(base_dir or os.getcwd())
        return cls(_normalized(json.dumps(plain(d)), "json", base, name), base, name)

    @classmethod
    def demo(cls) -> "Scene":
        """The built-in demo scene (what `chiaro render` renders without a scene)."""
        return cls.from_toml(_chiaro.DEMO_SCENE_TOML, name="demo scene")

    def to_toml(self) -> str:
        """The scene as a scene file: every key, meshes inline; relative paths
        are relative to the scene's folder. `Scene.from_toml` reads it back equal."""
        text, meshes = self._json()
        return _chiaro.to_toml(text, self._base, self._origin, meshes)

    def to_dict(self) -> dict:
        """The scene's tables as plain dicts (Python meshes as `chiaro.Mesh`)."""
        return copy.deepcopy(self._doc)

    def copy(self) -> "Scene":
        """An independent copy (meshes are shared: they never change)."""
        return Scene(copy.deepcopy(self._doc), self._base, self._origin)

    # Tables -------------------------------------------------------------
    def __getattr__(self, key: str):
        if key.startswith("_") or key not in _TOP:
            raise AttributeError(key)
        value = self._doc[key]
        if key in _LISTS:
            return TableList(value, self)
        if key == "materials":
            return TableMap(value, self)
        if key == "render":
            return RenderTable(value, self, self)
        return Table(value, self)

    def __setattr__(self, key: str, value) -> None:
        if key.startswith("_"):
            object.__setattr__(self, key, value)
        elif key in _TOP:
            if key == "camera":
                value = _cpos(value) or value
            self._edit(self._doc, key, plain(value))
        elif key == "camera_position":
            self.camera_position_set(value)
        else:
            raise AttributeError(f"a scene has no `{key}`; its tables are {', '.join(_TOP)}")

    @property
    def camera_position(self):
        """The camera as PyVista's cpos: (position, focal point, view up)."""
        c = self._doc["camera"]
        return (tuple(c["eye"]), tuple(c["target"]), tuple(c["up"]))

    def camera_position_set(self, cpos) -> None:
        """Sets the camera from PyVista's cpos (position, focal point, view up)."""
        keys = _cpos(cpos)
        if keys is None:
            raise ValueError("a camera position is (position, focal point, view up), three 3-vectors")
        self.camera = {**self._doc["camera"], **keys}

    # Objects ------------------------------------------------------------
    def add_mesh(self, vertices, faces=None, normals=None, uvs=None, colors=None,
                 material=None, shading=None, name=None, face_ids=None, **keys) -> Table:
        """Adds a mesh: `vertices` (n×3) and `faces` (m×3 vertex indices,
        counter-clockwise seen from outside) as numpy arrays of any numeric
        dtype and order, or a trimesh.Trimesh, pyvista.PolyData,
        `chiaro.Mesh` or `chiaro.load_step` result in place of both.
        `normals` (n×3) are used as given (`normals = "file"`); `uvs` (n×2);
        `colors` (n×3 or n×4: floats linear RGB, 8-bit integers sRGB) replace
        the material colour. `face_ids` (m, whole numbers) names the model face
        of each triangle (a `load_step` result brings its B-rep faces'): the
        feature edges are then exactly the edges between two faces, not
        chosen by `render.edge_angle`. `material` names a material or is a dict of one
        (added as `name`); `shading` is "flat", "gouraud" or "phong"; other
        object keys (`position`, `rotation`, `scale`, `edges`, ...) as in the
        scene format. Returns the object's table."""
        mesh, own_normals = as_mesh(vertices, faces, normals, uvs, colors, face_ids)
        table = {"shape": "mesh", **_PLACEHOLDER}
        if own_normals and "normals" not in keys:
            table["normals"] = "file"
        return self._add_object(table, mesh, material, shading, name, keys)

    def add_shape(self, shape: str, material=None, shading=None, name=None, **keys) -> Table:
        """Adds a shape as in the scene format: `add_shape("sphere", radius=1)`,
        `add_shape("box", size=[1, 2, 3], position=[0, 1, 0])`, ..."""
        return self._add_object({"shape": shape}, None, material, shading, name, keys)

    def _add_object(self, table, mesh, material, shading, name, keys) -> Table:
        table.update(plain(keys))
        if shading is not None:
            if shading not in _SHADINGS:
                raise ValueError(f"shading must be one of {', '.join(_SHADINGS)}, not {shading!r}")
            table["shading"] = shading
        if isinstance(material, dict):
            material_name = name or f"object{len(self._doc['objects'])}"
            self.materials[material_name] = material
            material = material_name
        if material is not None:
            table["material"] = material
        if mesh is not None:
            table[_MESH] = mesh
        if name is not None:
            table[_NAME] = str(name)
        self._append(self._doc["objects"], table)
        return self.objects[len(self._doc["objects"]) - 1]

    def object(self, name: str) -> Table:
        """The object added with `name`."""
        for d in self._doc["objects"]:
            if d.get(_NAME) == name:
                return Table(d, self)
        raise KeyError(f"no object named {name!r}")

    # Rendering ----------------------------------------------------------
    def render_image(self, width=None, height=None, samples=None, passes=None, threads=None) -> Image:
        """Renders one frame (`scene.render(...)` is the same). `width`,
        `height` and `samples` default to the scene's `[image]`; `passes` lists
        extra outputs ("rgba", "depth", "id", "normal", or "all"); `threads`
        bounds the threads (default: every core). The GIL is released while it
        renders."""
        return self._frame(width, height, samples, passes, threads)

    def screenshot(self, filename=None, window_size=None, return_img=True):
        """PyVista's name: renders at `window_size` (width, height), saves to
        `filename` if given, and returns the H×W×3 uint8 array."""
        width, height = window_size if window_size is not None else (None, None)
        image = self._frame(width, height, None, None, None)
        if filename is not None:
            image.save(filename)
        return image.array if return_img else None

    def _frame(self, width, height, samples, passes, threads) -> Image:
        image = {k: v for k, v in (("width", width), ("height", height), ("samples", samples)) if v is not None}
        if self._renderer is None:
            self._renderer = Renderer(self, threads=threads, _share=True)
        return self._renderer._frame(image, passes, threads)

    # Bookkeeping --------------------------------------------------------
    def _json(self, image=None, parts=False):
        """The scene as JSON text for the engine, and (object index, mesh)
        pairs; with `parts`, STEP and IGES files are tessellated and sent as
        meshes (to render), else left as files (to check and write)."""
        doc = dict(self._doc)
        if image:
            doc["image"] = {**doc["image"], **image}
        objects, meshes = [], []
        for i, d in enumerate(doc["objects"]):
            d = {k: v for k, v in d.items() if k not in (_MESH, _NAME)}
            mesh = self._doc["objects"][i].get(_MESH)
            cad = d.get("shape") == "mesh" and os.path.splitext(str(d.get("file", "")))[1].lower() in _CAD_EXTENSIONS
            if cad and parts:
                # A STEP or IGES part: tessellated here, with its B-rep normals
                # unless the object asks for others.
                mesh = _cad_mesh(os.path.join(self._base, d.pop("file")))
                if d.get("normals", "average") == "average":
                    d["normals"] = "file"
            if mesh is not None:
                d = {k: v for k, v in d.items() if k not in _ARRAY_KEYS}
                d.update(_PLACEHOLDER)
                meshes.append((i, mesh._handle))
            objects.append(d)
        doc["objects"] = objects
        return json.dumps(doc), meshes

    def _edit(self, container, key, value) -> None:
        """Sets `container[key]`; the whole scene is checked, the change undone if refused."""
        old = container.get(key, _MISSING) if isinstance(container, dict) else container[key]
        if isinstance(old, dict) and isinstance(value, dict):
            hidden = {k: v for k, v in old.items() if k.startswith("__")}
            value = {**value, **hidden}
        container[key] = value
        try:
            tables = isinstance(value, dict) or (isinstance(value, list) and any(isinstance(v, dict) for v in value))
            self._renormalize() if tables else self._check()
        except Exception:
            if old is _MISSING:
                del container[key]
            else:
                container[key] = old
            raise
        self._version += 1

    def _append(self, items: list, table) -> None:
        items.append(table)
        try:
            self._renormalize()
        except Exception:
            items.pop()
            raise
        self._version += 1

    def _remove(self, container, key) -> None:
        old = container[key]
        del container[key]
        try:
            self._check()
        except Exception:
            container.insert(key, old) if isinstance(container, list) else container.__setitem__(key, old)
            raise
        self._version += 1

    def _check(self) -> None:
        text, meshes = self._json()
        _chiaro.check(text, self._base, self._origin, meshes)

    def _renormalize(self) -> None:
        """Every table filled in with its defaults again (after a table was added or replaced)."""
        text, _ = self._json()
        doc = _normalized(text, "json", self._base, self._origin)
        for new, old in zip(doc["objects"], self._doc["objects"]):
            for k in (_MESH, _NAME):
                if k in old:
                    new[k] = old[k]
            if _MESH in old:
                for k in _ARRAY_KEYS:
                    new.pop(k, None)
        _merge(self._doc, doc)

    def __eq__(self, other) -> bool:
        return isinstance(other, Scene) and self._doc == other._doc

    def __getstate__(self):
        return {"doc": self._doc, "base": self._base, "origin": self._origin}

    def __setstate__(self, state):
        self.__init__(state["doc"], state["base"], state["origin"])

    def __repr__(self) -> str:
        counts = ", ".join(f"{len(self._doc[k])} {k}" for k in ("lights", "materials", "objects", "sections"))
        return f"chiaro.Scene({self._origin!r}: {counts})"


_MISSING = object()


def _merge(old, new):
    """`new` written into `old` in place, so tables already handed out stay
    tables of the scene; returns what takes `old`'s place."""
    if isinstance(old, dict) and isinstance(new, dict):
        for k in [k for k in old if k not in new and not k.startswith("__")]:
            del old[k]
        for k, v in new.items():
            old[k] = _merge(old[k], v) if k in old else v
        return old
    if isinstance(old, list) and isinstance(new, list) and all(isinstance(v, dict) for v in old + new):
        kept = [_merge(o, n) for o, n in zip(old, new)]
        old[:] = kept + new[len(old):]
        return old
    return new


def _normalized(text: str, format: str, base: str, origin: str) -> dict:
    """The scene's tables with every key (the engine's writer leaves empty arrays out)."""
    return _filled(json.loads(_chiaro.normalize(text, format, base, origin)))


def _filled(doc: dict) -> dict:
    for key in _LISTS:
        doc.setdefault(key, [])
    doc.setdefault("materials", {})
    return doc


class Renderer:
    """A scene ready to render many frames: its geometry is built once, and
    changes between frames (`renderer.camera = ...`,
    `renderer.lights[0].intensity = [1, 0, 0]`, `renderer.objects[2].position
    = ...`) redo only what they invalidate. It holds its own copy of the
    scene (`renderer.scene`); `threads` bounds its threads."""

    def __init__(self, scene: Scene, threads=None, _share=False):
        object.__setattr__(self, "scene", scene if _share else scene.copy())
        text, meshes = self.scene._json(parts=True)
        engine = _chiaro.Engine(text, self.scene._base, self.scene._origin, meshes, threads)
        object.__setattr__(self, "_engine", engine)
        object.__setattr__(self, "_shown", (self.scene._version, {}))
        object.__setattr__(self, "_threads", threads)

    def __getattr__(self, key: str):
        if key.startswith("_"):
            raise AttributeError(key)
        if key == "render":
            return RenderTable(self.scene._doc["render"], self.scene, self)
        return getattr(self.scene, key)

    def __setattr__(self, key: str, value) -> None:
        setattr(self.scene, key, value)

    def render_image(self, width=None, height=None, samples=None, passes=None, threads=None) -> Image:
        """Renders one frame with the changes made since the last one
        (`renderer.render(...)` is the same); arguments as `Scene.render_image`."""
        image = {k: v for k, v in (("width", width), ("height", height), ("samples", samples)) if v is not None}
        return self._frame(image, passes, threads)

    def screenshot(self, filename=None, window_size=None, return_img=True):
        """As `Scene.screenshot`."""
        width, height = window_size if window_size is not None else (None, None)
        image = self.render_image(width, height)
        if filename is not None:
            image.save(filename)
        return image.array if return_img else None

    @property
    def triangle_count(self) -> int:
        """Triangles drawn (after tessellation and section cuts)."""
        self._sync({})
        return self._engine.triangle_count

    @property
    def warnings(self) -> list:
        """What the engine tolerated but wants known."""
        return self._engine.warnings

    @property
    def bounds(self):
        """((min x, y, z), (max x, y, z)) of the objects as placed, or None."""
        return self._engine.bounds

    def _sync(self, image: dict) -> None:
        """Shows the scene's current state (with `image` overrides) in the engine."""
        state = (self.scene._version, image)
        if state != self._shown:
            text, meshes = self.scene._json(image, parts=True)
            self._engine.update(text, self.scene._base, self.scene._origin, meshes)
            object.__setattr__(self, "_shown", state)

    def _frame(self, image: dict, passes, threads) -> Image:
        if threads is not None and threads != self._threads:
            self._engine.set_threads(threads)
            object.__setattr__(self, "_threads", threads)
        self._sync(image)
        names = _pass_names(passes)
        width, height, pixels, extra = self._engine.render(names)
        svg = self._engine.render_svg() if self.scene._doc["render"]["style"] != "shaded" else None
        return Image(width, height, pixels, extra, svg)


def _pass_names(passes) -> list:
    if passes is None:
        return []
    if isinstance(passes, str):
        passes = ["rgba", "depth", "id", "normal"] if passes == "all" else passes.split(",")
    names = [p.strip() for p in passes]
    for p in names:
        if p not in ("rgba", "depth", "id", "normal"):
            raise ValueError(f"unknown pass {p!r}: the passes are rgba, depth, id, normal (or \"all\")")
    return names
