"""Scenes: reading, the tables with the scene format's names, changes checked
by the engine (the same one-line messages), and the TOML round trip."""

import glob
import os
import subprocess

import pytest

import chiaro
from conftest import REPO, cli, lit_scene

EXAMPLES = sorted(glob.glob(os.path.join(REPO, "examples", "*.toml")))


def test_examples_exist():
    assert len(EXAMPLES) >= 5


@pytest.mark.parametrize("path", EXAMPLES, ids=os.path.basename)
def test_to_toml_round_trips_every_example(path):
    scene = chiaro.Scene.load(path)
    again = chiaro.Scene.from_toml(scene.to_toml(), base_dir=os.path.dirname(path), name=path)
    assert again == scene
    assert again.to_toml() == scene.to_toml()


def test_from_dict_reads_the_same_keys_as_toml():
    toml = '[camera]\neye = [1.0, 2.0, 3.0]\n[[lights]]\ntype = "point"\nposition = [0.0, 5.0, 0.0]\n[[objects]]\nshape = "sphere"\nradius = 2.0\n'
    d = {"camera": {"eye": [1, 2, 3]}, "lights": [{"type": "point", "position": [0, 5, 0]}],
         "objects": [{"shape": "sphere", "radius": 2}]}
    assert chiaro.Scene.from_dict(d) == chiaro.Scene.from_toml(toml)


def test_tables_read_with_their_names_and_defaults():
    s = chiaro.Scene.demo()
    assert len(s.lights) == 3 and s.lights[0].type == "ambient"
    assert s.image.width > 0 and s.image.samples in (1, 4, 8, 16)
    assert s.render.shading in ("flat", "gouraud", "phong")
    assert s.camera.fov > 0 and len(s.camera.eye) == 3
    assert "floor" in s.materials and 0 <= s.materials["floor"].ks <= 1
    assert s.objects[0].shape == "plane" and s.objects[0].material == "floor"
    assert s.shadows.method in ("map", "ray")
    assert len(s.sections) == 0
    with pytest.raises(AttributeError, match="no key `nope`"):
        s.camera.nope


def test_changes_are_checked_and_undone_when_refused():
    s = chiaro.Scene.demo()
    s.materials["floor"].ks = 0.25
    assert s.materials["floor"].ks == 0.25
    fov = s.camera.fov
    with pytest.raises(chiaro.ChiaroError) as e:
        s.camera.fov = -3
    assert str(e.value) == "scene demo scene: `camera.fov` must be strictly between 0 and 180, got -3"
    assert s.camera.fov == fov
    with pytest.raises(chiaro.ChiaroError, match="material"):
        s.objects[0].material = "no such material"
    n = len(s.lights)
    with pytest.raises(chiaro.ChiaroError):
        s.lights.append({"type": "spot"})
    assert len(s.lights) == n


def test_added_tables_get_their_defaults():
    s = chiaro.Scene()
    s.lights.append({"type": "point", "position": [1, 2, 3]})
    assert s.lights[0].intensity == (1.0, 1.0, 1.0)
    s.materials["red"] = {"color": [1, 0, 0]}
    assert s.materials["red"].shininess == 32
    s.sections.append({"point": [0, 0, 0], "normal": [1, 0, 0]})
    assert len(s.sections) == 1
    del s.sections[0]
    assert len(s.sections) == 0


def test_errors_are_value_errors_with_the_parser_s_line():
    assert issubclass(chiaro.ChiaroError, ValueError)
    with pytest.raises(chiaro.ChiaroError) as e:
        chiaro.Scene.from_toml("[camera]\nfov = 300\n", name="part.toml")
    assert str(e.value) == "scene part.toml line 2: `camera.fov` must be strictly between 0 and 180, got 300"


@pytest.mark.parametrize("case", ["bad value", "missing file"])
def test_load_gives_the_same_message_as_the_command(tmp_path, case):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[objects]]\nshape = "sphere"\nradius = -1.0\n')
    path = {"bad value": bad, "missing file": tmp_path / "none.toml"}[case]
    with pytest.raises(chiaro.ChiaroError) as e:
        chiaro.Scene.load(str(path))
    command = cli()
    if command is None:
        pytest.skip("the chiaro command is not built (cargo build --release)")
    run = subprocess.run([command, "render", str(path), "-o", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert run.returncode != 0
    assert str(e.value) in run.stderr.strip()


def test_camera_as_pyvista_cpos():
    s = chiaro.Scene.demo()
    s.camera = [(6, 3, 6), (0, 0.5, 0), (0, 1, 0)]
    assert s.camera.eye == (6, 3, 6) and s.camera.target == (0, 0.5, 0) and s.camera.fit is False
    assert s.camera_position == ((6, 3, 6), (0, 0.5, 0), (0, 1, 0))
    s.camera_position = ((1, 2, 3), (0, 0, 0), (0, 0, 1))
    assert s.camera.up == (0, 0, 1)


def test_unknown_table_and_copy():
    s = chiaro.Scene.demo()
    with pytest.raises(AttributeError, match="tables are"):
        s.lightz = []
    c = s.copy()
    c.lights[1].intensity = [0, 0, 1]
    assert s.lights[1].intensity != c.lights[1].intensity


def test_tables_handed_out_stay_tables_of_the_scene():
    s = chiaro.Scene.demo()
    camera, light = s.camera, s.lights[1]
    s.lights.append({"type": "point", "position": [0, 9, 0]})
    s.materials["new"] = {"ks": 0.1}
    camera.fov = 50
    light.intensity = [0.3, 0.3, 0.3]
    assert s.camera.fov == 50 and s.lights[1].intensity == (0.3, 0.3, 0.3)


def test_a_light_s_own_diffuse_and_specular_intensities():
    """Issue 14: `diffuse` and `specular` on a light, set from Python, render
    as the scene format's keys do: no highlight with specular 0, only the
    highlight with diffuse 0; absent, they follow `intensity`."""
    s = lit_scene()
    s.image.background = [0, 0, 0]
    s.lights[1].intensity = [0.6, 0.6, 0.6]
    s.add_shape("sphere", radius=1, segments=32)
    assert "diffuse" not in s.lights[1]
    both = s.render().array.astype(int)
    s.render.terms = ["ambient"]
    ambient = s.render().array.astype(int)
    s.render.terms = ["ambient", "diffuse", "specular"]
    s.lights[1].specular = [0, 0, 0]
    matte = s.render().array.astype(int)
    s.lights[1].diffuse = [0, 0, 0]
    s.lights[1].specular = [0.6, 0.6, 0.6]
    shine = s.render().array.astype(int)
    assert matte.max() < both.max() and shine.max() > ambient.max()
    assert abs((matte - ambient) + (shine - ambient) + ambient - both).max() <= 2   # the parts add up
    assert s.lights[1].diffuse == (0, 0, 0)
    with pytest.raises(chiaro.ChiaroError, match="lights.1.diffuse"):
        s.lights[1].diffuse = [-1, 0, 0]
    assert chiaro.Scene.from_toml(s.to_toml()).lights[1].specular == pytest.approx((0.6, 0.6, 0.6))
