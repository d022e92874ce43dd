"""The public API: every name documented, in the stubs, and the stubs
type-check a user's program (with mypy, when it is installed)."""

import inspect
import os
import subprocess
import sys

import pytest

import chiaro

PACKAGE = os.path.dirname(chiaro.__file__)


def public_members(obj):
    """The public functions and properties chiaro defines on `obj` (not those
    it inherits from other packages, such as the widget's from ipywidgets)."""
    for name, member in inspect.getmembers(obj):
        function = member.fget if isinstance(member, property) else member
        ours = (getattr(function, "__module__", None) or "").startswith("chiaro")
        if not name.startswith("_") and ours and (inspect.isfunction(member) or isinstance(member, property)):
            yield name, member


def test_everything_public_has_a_docstring():
    missing = []
    for name in chiaro.__all__:
        obj = getattr(chiaro, name)
        if isinstance(obj, str):
            continue
        if not inspect.getdoc(obj):
            missing.append(name)
        if inspect.isclass(obj):
            missing += [f"{name}.{m}" for m, member in public_members(obj) if not inspect.getdoc(member)]
    assert not missing


def test_the_stubs_name_every_public_name():
    stubs = open(os.path.join(PACKAGE, "__init__.pyi")).read()
    for name in chiaro.__all__:
        assert f"{name}" in stubs, name
    assert os.path.exists(os.path.join(PACKAGE, "py.typed"))


def test_the_stubs_type_check_a_program(tmp_path):
    pytest.importorskip("mypy", reason="mypy is not installed")
    program = tmp_path / "use.py"
    program.write_text(
        "import chiaro\nimport numpy as np\n"
        "s = chiaro.Scene.demo()\ns.camera.fov = 50\n"
        "img: chiaro.Image = s.render(width=10, height=10)\na: np.ndarray = img.array\n"
        "r = chiaro.Renderer(s, threads=1)\nr.lights[0].intensity = [1, 1, 1]\n"
        "jobs = chiaro.turntable(s, frames=2)\nout = chiaro.render_many(jobs)\n"
    )
    bad = tmp_path / "bad.py"
    bad.write_text("import chiaro\nchiaro.Scene.load(1, 2, 3)\n")
    run = lambda p: subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", str(p)], capture_output=True, text=True)
    good = run(program)
    assert good.returncode == 0, good.stdout
    assert run(bad).returncode != 0
