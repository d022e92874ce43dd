"""The course notebook (examples/notebooks/course.ipynb) runs from top to
bottom: every cell, its assertions included, in a fresh kernel. Skips when
nbclient, nbformat or ipykernel cannot be installed."""

import os

import pytest

from conftest import REPO

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

NOTEBOOK = os.path.join(REPO, "examples", "notebooks", "course.ipynb")


def test_the_course_notebook_runs():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=120, kernel_name="python3",
                                     resources={"metadata": {"path": os.path.dirname(NOTEBOOK)}})
    client.execute()
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    printed = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "segments: flat" in printed and "far-floor contrast" in printed and "stud pattern" in printed
