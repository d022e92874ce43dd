"""docs/python.md: its first example runs as written, and the error it
quotes is the engine's message."""

import os
import re

import pytest

import chiaro
from conftest import REPO

DOC = open(os.path.join(REPO, "docs", "python.md"), encoding="utf-8").read()


def test_the_first_example_runs(tmp_path, monkeypatch):
    code = re.search(r"```python\n(.*?)```", DOC, re.S).group(1)
    monkeypatch.chdir(REPO)
    code = code.replace('image.save("out.png")', f'image.save({str(tmp_path / "out.png")!r})')
    namespace = {}
    exec(compile(code, "docs/python.md", "exec"), namespace)
    assert namespace["image"].depth.shape == (480, 640)
    assert (tmp_path / "out.png").exists()


def test_the_quoted_error_is_the_engine_s(monkeypatch):
    quoted = re.search(r"chiaro\.ChiaroError: (.*)", DOC).group(1)
    monkeypatch.chdir(REPO)
    scene = chiaro.Scene.load("examples/sweep.toml")
    with pytest.raises(chiaro.ChiaroError) as e:
        scene.camera.fov = -3
    assert str(e.value) == quoted
