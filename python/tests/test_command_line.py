"""`python -m chiaro`: the `chiaro` binary's command line, the same code (the
same bytes out, the same errors), with STEP and IGES parts added."""

import subprocess
import sys

import pytest

import chiaro
from chiaro import _chiaro
from conftest import cli, shared_model

FEATURETYPE = ("cad", "trimesh_parts", "featuretype.STEP")


def python_chiaro(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "chiaro", *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_it_is_the_binary_s_command_line(tmp_path):
    binary = cli()
    if binary is None:
        pytest.skip("the chiaro binary is not built (cargo build --release)")
    size = ["--width", "160", "--height", "90"]
    ours = python_chiaro("render", "-o", tmp_path / "a.png", *size)
    theirs = subprocess.run([binary, "render", "-o", tmp_path / "b.png", *size], capture_output=True, text=True)
    assert ours.returncode == theirs.returncode == 0, ours.stderr
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    for args in (["--version"], ["render", "--frobnicate"], ["render", str(tmp_path / "none.toml"), "-o", str(tmp_path / "c.png")]):
        ours, theirs = python_chiaro(*args), subprocess.run([binary, *args], capture_output=True, text=True)
        assert (ours.returncode, ours.stdout, ours.stderr) == (theirs.returncode, theirs.stdout, theirs.stderr), args
    assert python_chiaro("render", "--frobnicate").returncode == 2


def test_it_renders_and_describes_a_step_part(tmp_path):
    pytest.importorskip("OCP", reason="OpenCASCADE is not installed (pip install .[step])")
    path = shared_model(*FEATURETYPE)
    out = tmp_path / "part.png"
    done = python_chiaro("render", path, "--up", "z", "--ground", "--width", "160", "--height", "120", "-o", out)
    assert done.returncode == 0, done.stderr
    triangles = len(chiaro.load_step(path).faces)
    assert f"160x120 px, 4 samples, {triangles + 2} triangles" in done.stdout  # the part and the ground's two
    assert out.stat().st_size > 1000
    info = python_chiaro("info", path)
    assert info.returncode == 0, info.stderr
    assert f"triangles       {triangles:,}" in info.stdout
    # A scene naming the part renders too, from the scene's folder.
    (tmp_path / "part.toml").write_text(f'[[objects]]\nshape = "mesh"\nfile = "{path}"\n[camera]\nfit = true\n')
    assert python_chiaro("render", tmp_path / "part.toml", "-o", tmp_path / "scene.png").returncode == 0


def test_a_part_that_cannot_be_read_is_one_line(tmp_path, capfd):
    missing = python_chiaro("render", tmp_path / "none.step", "-o", tmp_path / "x.png")
    assert missing.returncode == 1
    assert missing.stderr == f"chiaro: error: {tmp_path / 'none.step'}: no such file\n"
    assert not (tmp_path / "x.png").exists()

    def without_opencascade(path):
        raise ImportError("chiaro.load_step needs OpenCASCADE: install chiaro with the step extra")

    (tmp_path / "p.stp").write_text("ISO-10303-21;\n")
    status = _chiaro.run_command_line(["chiaro", "info", str(tmp_path / "p.stp")], without_opencascade)
    assert status == 1
    err = capfd.readouterr().err
    assert err.count("\n") == 1 and "needs OpenCASCADE" in err and "p.stp" in err
