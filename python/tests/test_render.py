"""Frames: the image and its passes as numpy, files and notebook output,
PNGs byte-identical to the command's, the Renderer's live changes equal to
fresh renders, threads, and the GIL released while rendering."""

import os
import subprocess
import threading
import time

import numpy as np
import pytest

import chiaro
from conftest import cli, lit_scene


def test_image_array_and_size_overrides():
    s = chiaro.Scene.demo()
    image = s.render(width=64, height=48, samples=1)
    assert image.array.shape == (48, 64, 3) and image.array.dtype == np.uint8
    assert image.array.base is not None  # a view of the engine's buffer, not a copy
    assert s.image.width != 64  # the scene keeps its own size


def test_passes():
    s = lit_scene(80, 60)
    s.add_shape("sphere", radius=0.5)
    image = s.render(passes="all")
    assert image.depth.shape == (60, 80) and image.depth.dtype == np.float32
    assert np.isinf(image.depth[0, 0]) and np.isfinite(image.depth[30, 40])
    assert image.ids[30, 40] == 0 and image.ids[0, 0] == -1
    assert image.triangle_ids[30, 40] >= 0
    n = image.normal[image.ids == 0]
    assert np.allclose(np.linalg.norm(n, axis=1), 1, atol=1e-4)
    linear = image.linear()
    assert linear.shape == (60, 80, 4) and linear[30, 40, 3] == 1.0 and linear[0, 0, 3] == 0.0
    assert image.alpha.shape == (60, 80, 4)
    with pytest.raises(ValueError, match="no depth pass"):
        s.render().depth
    with pytest.raises(ValueError, match="unknown pass"):
        s.render(passes=["colour"])


def test_png_is_byte_identical_to_the_command(tmp_path):
    command = cli()
    if command is None:
        pytest.skip("the chiaro command is not built (cargo build --release)")
    out = tmp_path / "cli.png"
    subprocess.run([command, "render", "-o", str(out), "--width", "160", "--height", "120"], check=True, capture_output=True)
    image = chiaro.Scene.demo().render(width=160, height=120)
    image.save(tmp_path / "py.png")
    assert (tmp_path / "py.png").read_bytes() == out.read_bytes()
    assert image._repr_png_() == out.read_bytes()


def test_save_formats_and_screenshot(tmp_path):
    s = lit_scene()
    s.add_shape("box")
    a = s.screenshot(str(tmp_path / "shot.png"), window_size=(40, 30))
    assert a.shape == (30, 40, 3) and (tmp_path / "shot.png").read_bytes()[:4] == b"\x89PNG"
    s.render().save(tmp_path / "a.npy")
    assert np.load(tmp_path / "a.npy").shape == (72, 96, 3)
    with pytest.raises(ValueError, match="line view"):
        s.render().save(tmp_path / "a.svg")
    with pytest.raises(ValueError, match="unknown image format"):
        s.render().save(tmp_path / "a.bmp")
    assert s.render()._repr_svg_() is None
    s.render.style = "hidden-line"
    drawing = s.render()
    assert drawing._repr_svg_().startswith("<?xml") and "<path" in drawing.svg
    drawing.save(tmp_path / "a.svg")


def changed_demo(change):
    s = chiaro.Scene.demo()
    s.image.width, s.image.height = 160, 120
    change(s)
    return s


CHANGES = {
    "camera": lambda s: setattr(s, "camera", ((6, 3, 6), (0, 0.5, 0), (0, 1, 0))),
    "light intensity": lambda s: setattr(s.lights[1], "intensity", [1, 0, 0]),
    "material": lambda s: setattr(s.materials["floor"], "ks", 0.9),
    "object position": lambda s: setattr(s.objects[1], "position", [0.2, 0.5, 0.1]),
    "shading": lambda s: setattr(s.render, "shading", "flat"),
    "section": lambda s: s.sections.append({"point": [0, 0.5, 0], "normal": [1, 0, 0]}),
}


@pytest.mark.parametrize("name", CHANGES)
def test_live_changes_render_as_a_fresh_scene(name):
    renderer = chiaro.Renderer(changed_demo(lambda s: None))
    before = renderer.render()
    CHANGES[name](renderer)
    after = renderer.render()
    fresh = changed_demo(CHANGES[name]).render()
    assert np.array_equal(after.array, fresh.array)
    assert not np.array_equal(after.array, before.array)


def test_threads_give_the_same_image():
    s = changed_demo(lambda s: None)
    one = chiaro.Renderer(s, threads=1).render()
    two = chiaro.Renderer(s, threads=2).render()
    assert np.array_equal(one.array, two.array)
    assert np.array_equal(s.render(threads=1).array, two.array)


def test_the_gil_is_released_while_rendering():
    s = changed_demo(lambda s: None)
    renderer = chiaro.Renderer(s, threads=1)
    renderer.render(width=640, height=480)
    done = threading.Event()
    thread = threading.Thread(target=lambda: (renderer.render(width=1280, height=960, samples=4), done.set()))
    start = time.perf_counter()
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # Python runs while the engine renders
    thread.join()
    assert time.perf_counter() - start > 0.05
    assert ticks > 10000


def test_render_errors_are_chiaro_errors():
    s = chiaro.Scene()
    s.add_shape("mesh", file="no-such-file.stl")
    with pytest.raises(chiaro.ChiaroError, match="no-such-file.stl"):
        s.render()


def test_placements_draw_copies_that_the_id_pass_tells_apart():
    s = lit_scene(240, 120)
    s.camera.eye = [0, 0, 8]
    s.camera.target = [0, 0, 0]
    s.add_shape("sphere", radius=0.5, placements=[{"position": [-1.5, 0, 0]}, {"position": [0, 0, 0]},
                                                  {"position": [1.5, 0, 0], "scale": 0.5}])
    s.add_shape("box", position=[0, -2, 0])
    image = s.render(passes=["id"])
    ids, copies = image.ids, image.instance_ids
    seen = {int(c): int((copies[ids == 0] == c).sum()) for c in np.unique(copies[ids == 0])}
    assert sorted(seen) == [0, 1, 2]
    assert abs(seen[0] - seen[1]) < 0.1 * seen[1] and seen[1] > 3 * seen[2]  # the third at half the size: a quarter of the area
    column = lambda c: np.nonzero((ids == 0) & (copies == c))[1].mean()
    assert column(0) < column(1) < column(2)  # left to right, as placed
    assert set(np.unique(copies[ids == -1])) == {-1}
    assert set(np.unique(copies[ids == 1])) <= {0}  # an object drawn once is its copy 0
    again = chiaro.Scene.from_toml(s.to_toml())
    assert np.array_equal(again.render().array, s.render().array)
