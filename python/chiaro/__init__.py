"""chiaro: a fast CPU renderer for the visual realism of CAD and geometric
models, from Python. Scenes in the scene format (`Scene.load`,
`Scene.from_toml`, `Scene.from_dict`, or built in code with `add_mesh` and
`add_shape`), meshes from numpy, trimesh and PyVista, STEP and IGES parts
through OpenCASCADE (`load_step`, the `step` extra), frames as numpy arrays
(`Scene.render`, `Renderer` for many frames with live changes), and batches
on any `concurrent.futures` executor, Dask's included (`render_many`);
`Viewer(scene)` in a notebook (the `notebook` extra: anywidget), and
`python -m chiaro`, the command line. Everything that renders is the Rust
engine; docs/python.md is the guide."""

from ._chiaro import ChiaroError, __version__
from ._arrays import Mesh
from ._image import Image
from ._scene import RenderTable, Renderer, Scene
from ._tables import Table, TableList, TableMap
from .batch import BatchError, Job, render_many, turntable
from .step import StepMesh, load_step

__all__ = [
    "BatchError",
    "ChiaroError",
    "Image",
    "Job",
    "Mesh",
    "RenderTable",
    "Renderer",
    "Scene",
    "Table",
    "TableList",
    "TableMap",
    "StepMesh",
    "load_step",
    "render_many",
    "turntable",
    "Viewer",
    "__version__",
]


def __getattr__(name):
    # chiaro.Viewer: imported when first used, so that `import chiaro` does
    # not load the notebook's widget machinery.
    if name == "Viewer":
        from .widget import Viewer

        return Viewer
    raise AttributeError(f"module 'chiaro' has no attribute {name!r}")
