"""`Image`: one rendered frame, its 8-bit pixels and the passes asked for, as
numpy arrays that own the engine's buffers (no copy)."""

from __future__ import annotations

import os
import tempfile

import numpy as np

from . import _chiaro

__all__ = ["Image"]


class Image:
    """A frame: `.array` (H×W×3 uint8, rows top to bottom, as encoded by
    `[image] output`), `.linear()` (H×W×4 float32 linear RGBA, alpha =
    coverage), `.depth` (H×W float32 view-space depth, inf where nothing is
    seen), `.ids` (H×W int64 object index, -1 for background),
    `.instance_ids`, `.triangle_ids`, `.normal` (H×W×3 float32); the passes need
    `render(passes=...)`. `.svg` holds a line view's drawing. Shown by
    Jupyter as PNG (line views also as SVG)."""

    def __init__(self, width, height, pixels, passes=None, svg=None):
        self.width = int(width)
        self.height = int(height)
        self.array = pixels.reshape(self.height, self.width, 3)
        self._passes = passes or {}
        self.svg = svg

    def _pass(self, key: str, name: str, channels: int):
        if key not in self._passes:
            raise ValueError(f"this frame has no {name} pass: render it with passes=[{name!r}] (or passes=\"all\")")
        shape = (self.height, self.width) + ((channels,) if channels > 1 else ())
        return self._passes[key].reshape(shape)

    def linear(self) -> np.ndarray:
        """Linear RGBA before encoding (H×W×4 float32; alpha: the covered
        fraction of the pixel's samples)."""
        return self._pass("rgba", "rgba", 4)

    @property
    def alpha(self) -> np.ndarray:
        """The H×W×4 uint8 image with coverage as alpha (needs the rgba pass)."""
        a = np.clip(np.round(self.linear()[:, :, 3] * 255.0), 0, 255).astype(np.uint8)
        return np.dstack([self.array, a])

    @property
    def depth(self) -> np.ndarray:
        """View-space depth (H×W float32): (p − eye)·forward, inf on the background."""
        return self._pass("depth", "depth", 1)

    @property
    def ids(self) -> np.ndarray:
        """The object each pixel shows (H×W int64 index into scene.objects, -1: none)."""
        return self._pass("object", "id", 1)

    @property
    def instance_ids(self) -> np.ndarray:
        """Which of its object's `placements` each pixel shows (H×W int64; 0
        for an object drawn once, -1: none)."""
        return self._pass("instance", "id", 1)

    @property
    def triangle_ids(self) -> np.ndarray:
        """The triangle of its object's mesh each pixel shows (H×W int64, -1: none)."""
        return self._pass("triangle", "id", 1)

    @property
    def normal(self) -> np.ndarray:
        """Unit world-space shading normal (H×W×3 float32, zero on the background)."""
        return self._pass("normal", "normal", 3)

    @property
    def shape(self):
        """(height, width, 3), as numpy."""
        return self.array.shape

    def __array__(self, dtype=None, copy=None):
        return self.array if dtype is None else self.array.astype(dtype)

    def png(self) -> bytes:
        """The image as PNG bytes."""
        return _chiaro.png_bytes(np.ascontiguousarray(self.array).reshape(-1), self.width, self.height)

    def save(self, path) -> None:
        """Writes `.png` (the image), `.svg` (a line view's drawing) or `.npy`
        (the array); the file is written beside and renamed, never half-written."""
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lower()
        if ext == ".png":
            data = self.png()
        elif ext == ".svg":
            if self.svg is None:
                raise ValueError(f"{path}: an SVG needs a line view: set render.style to \"wireframe\" or \"hidden-line\"")
            data = self.svg.encode()
        elif ext == ".npy":
            import io

            buf = io.BytesIO()
            np.save(buf, self.array)
            data = buf.getvalue()
        else:
            raise ValueError(f"{path}: unknown image format: the file name must end in .png, .svg or .npy")
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".chiaro-", suffix=ext)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    def _repr_png_(self) -> bytes:
        return self.png()

    def _repr_svg_(self):
        return self.svg

    def __eq__(self, other) -> bool:
        return isinstance(other, Image) and np.array_equal(self.array, other.array)

    def __repr__(self) -> str:
        passes = ", ".join(sorted(self._passes))
        return f"chiaro.Image({self.width}×{self.height}{', passes: ' + passes if passes else ''})"
