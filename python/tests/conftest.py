"""Shared helpers: the repository's folders, the shared models beside the
repository (skipped with a message when absent), and a small lit scene."""

import os
import shutil

import pytest

import chiaro

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(os.path.dirname(REPO), "shared", "data", "models")


def shared_model(*parts):
    """A model of ../shared/data/models beside the repository, or a skip."""
    path = os.path.join(MODELS, *parts)
    if not os.path.exists(path):
        pytest.skip(f"the shared models are not beside the repository ({os.path.join('..', 'shared', 'data', 'models', *parts)} is absent)")
    return path


def cli():
    """The `chiaro` command built in the repository's target folder, or None."""
    target = os.environ.get("CARGO_TARGET_DIR") or os.path.join(REPO, "target")
    path = os.path.join(target, "release", "chiaro")
    return path if os.path.exists(path) else shutil.which("chiaro")


def lit_scene(width=96, height=72):
    """An empty scene with an ambient and a point light and a fitted camera."""
    s = chiaro.Scene()
    s.image.width, s.image.height = width, height
    s.camera.fit = True
    s.lights.append({"type": "ambient", "intensity": [0.2, 0.2, 0.2]})
    s.lights.append({"type": "point", "position": [3, 4, 5]})
    return s
