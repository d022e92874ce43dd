"""The course notebook (examples/notebooks/course.ipynb) runs from top to
bottom: every cell, its assertions included, in a fresh kernel. Skips when
nbclient, nbformat or ipykernel cannot be installed."""

import os

import pytest

from conftest import REPO

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOKS = os.path.join(REPO, "examples", "notebooks")


def run(name):
    """Executes notebook `name` in a fresh kernel; its code cells' outputs."""
    path = os.path.join(NOTEBOOKS, name)
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=120, kernel_name="python3", resources={"metadata": {"path": NOTEBOOKS}})
    client.execute()
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    return outputs


def test_the_tour_runs_and_shows_its_images_and_the_viewer():
    pytest.importorskip("anywidget")
    outputs = run("tour.ipynb")
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 3  # the demo, the tetrahedron, the last frame
    widgets = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(widgets) == 1
    printed = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "brightest pixel by IL" in printed and "objects seen: [0, 1, 2, 3, 4, 5, 6]" in printed


def test_the_course_notebook_runs():
    outputs = run("course.ipynb")
    printed = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "segments: flat" in printed and "far-floor contrast" in printed and "stud pattern" in printed
