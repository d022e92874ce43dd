"""`chiaro.Viewer(scene)`: a scene in a notebook, interactive, over the
notebook's own widget channel (anywidget: JupyterLab, Notebook 7, VS Code
and hubs alike; no port of its own). Drag to orbit (shift-drag: pan), wheel
to zoom; sliders for each material's Ka, Kd, Ks and n, each light's
intensity, and the shading algorithm. Progressive like `chiaro view`: while
the pointer moves it shows frames at half size with one sample, and the
full still once it rests. Needs the `anywidget` package (`pip install
anywidget`)."""

from __future__ import annotations

import math
import pathlib

import numpy as np

from ._scene import Renderer, Scene

try:
    import anywidget
    import traitlets
except ImportError:  # the class below needs them; the error says so when used
    anywidget = None

__all__ = ["Viewer"]

# Radians of orbit per pixel dragged (as `chiaro view`'s turntable).
ORBIT_PER_PIXEL = 0.008
# Each wheel step moves the eye this fraction of the way to the target.
ZOOM_PER_STEP = 0.1
# The highest elevation the orbit reaches, short of the up axis.
MAX_ELEVATION = math.radians(89.0)

_SHADINGS = ("flat", "gouraud", "phong")


def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


if anywidget is None:
    class Viewer:
        """Needs anywidget: `pip install anywidget`."""

        def __init__(self, *args, **kwargs):
            raise ImportError("chiaro.Viewer needs the anywidget package: pip install anywidget")
else:
    class Viewer(anywidget.AnyWidget):
        """The scene's renderer shown as a widget; `viewer.renderer` is the
        `chiaro.Renderer` it draws with (change it, then `viewer.refresh()`)."""

        _esm = pathlib.Path(__file__).with_name("widget.js")
        frame = traitlets.Bytes(b"").tag(sync=True)  # the PNG shown
        still = traitlets.Bool(True).tag(sync=True)  # whether it is the full still
        controls = traitlets.Dict({}).tag(sync=True)  # what the sliders show

        def __init__(self, scene: Scene, width=None, height=None, **kwargs):
            super().__init__(**kwargs)
            self.renderer = Renderer(scene)
            image = self.renderer.scene.image
            self._size = (width or image.width, height or image.height)
            self._settle_camera()
            self.controls = self._controls()
            self.on_msg(self._message)
            self.refresh()

        def refresh(self, still=True) -> None:
            """Renders the renderer's scene again: the still, or a draft."""
            width, height = self._size
            if still:
                image = self.renderer.render(width=width, height=height)
            else:
                image = self.renderer.render(width=max(width // 2, 1), height=max(height // 2, 1), samples=1)
            self.frame = image.png()
            self.still = still

        # The camera ------------------------------------------------------
        def _settle_camera(self) -> None:
            """With `fit`, the camera the frame used, made explicit, so that
            orbit and zoom move from what is shown."""
            camera = self.renderer.scene.camera
            if camera.fit:
                # The engine shows the scene at the widget's size (the fit
                # depends on the aspect); no frame is rendered for it.
                self.renderer._sync({"width": self._size[0], "height": self._size[1]})
                eye, target, up, view_height = self.renderer._engine.fitted_camera
                self.renderer.camera = {**camera.to_dict(), "eye": list(eye), "target": list(target),
                                        "up": list(up), "view_height": view_height, "fit": False}

        def orbit(self, dx: float, dy: float) -> None:
            """Turntable: `dx` pixels turn the eye about the up axis through
            the target, `dy` pixels raise or lower it."""
            c = self.renderer.scene.camera
            eye, target, up = (np.array(v, dtype=float) for v in (c.eye, c.target, c.up))
            up = _unit(up)
            offset = eye - target
            distance = np.linalg.norm(offset)
            elevation = math.asin(float(np.clip(np.dot(offset, up) / distance, -1, 1)))
            flat = _unit(offset - np.dot(offset, up) * up)
            side = np.cross(up, flat)
            azimuth = -dx * ORBIT_PER_PIXEL
            flat = flat * math.cos(azimuth) + side * math.sin(azimuth)
            elevation = float(np.clip(elevation + dy * ORBIT_PER_PIXEL, -MAX_ELEVATION, MAX_ELEVATION))
            offset = distance * (flat * math.cos(elevation) + up * math.sin(elevation))
            self.renderer.camera = {**c.to_dict(), "eye": (target + offset).tolist()}

        def pan(self, dx: float, dy: float) -> None:
            """Moves eye and target together, `dx`, `dy` pixels across the view."""
            c = self.renderer.scene.camera
            eye, target, up = (np.array(v, dtype=float) for v in (c.eye, c.target, c.up))
            forward = _unit(target - eye)
            right = _unit(np.cross(forward, up))
            true_up = np.cross(right, forward)
            height = c.view_height if c.projection == "orthographic" else \
                2 * np.linalg.norm(target - eye) * math.tan(math.radians(c.fov) / 2)
            shift = (-dx * right + dy * true_up) * height / self._size[1]
            self.renderer.camera = {**c.to_dict(), "eye": (eye + shift).tolist(), "target": (target + shift).tolist()}

        def zoom(self, steps: float) -> None:
            """Moves the eye `steps` wheel steps towards the target (negative: away)."""
            c = self.renderer.scene.camera
            eye, target = np.array(c.eye, dtype=float), np.array(c.target, dtype=float)
            scale = (1 - ZOOM_PER_STEP) ** steps
            self.renderer.camera = {**c.to_dict(), "eye": (target + (eye - target) * scale).tolist(),
                                    "view_height": c.view_height * scale}

        # The panel -------------------------------------------------------
        def _controls(self) -> dict:
            s = self.renderer.scene
            materials = {name: {k: m[k] for k in ("ka", "kd", "ks", "shininess")} for name, m in s.materials.items()}
            lights = [{"type": l.type, "intensity": max(l.intensity)} for l in s.lights]
            # `size`: the still's, at which drafts (half size) are shown too.
            return {"materials": materials, "lights": lights, "shading": s.render.shading, "size": list(self._size)}

        def _message(self, _widget, message, _buffers) -> None:
            """A change from the page; one that is malformed or refused is
            left out (the page keeps the last frame)."""
            try:
                self._apply(message)
            except (KeyError, IndexError, TypeError, ValueError, AttributeError):
                pass

        def _apply(self, message) -> None:
            kind = message.get("type") if isinstance(message, dict) else None
            if kind == "orbit":
                self.orbit(float(message["dx"]), float(message["dy"]))
            elif kind == "pan":
                self.pan(float(message["dx"]), float(message["dy"]))
            elif kind == "zoom":
                self.zoom(float(message["steps"]))
            elif kind == "material":
                self.renderer.materials[message["name"]][message["key"]] = float(message["value"])
            elif kind == "light":
                light = self.renderer.lights[int(message["index"])]
                tint = np.array(light.intensity, dtype=float)
                tint = tint / tint.max() if tint.max() > 0 else np.ones(3)
                light.intensity = (tint * float(message["value"])).tolist()
            elif kind == "shading" and message.get("value") in _SHADINGS:
                self.renderer.render.shading = message["value"]
            elif kind != "rest":
                return
            self.refresh(still=kind == "rest")
