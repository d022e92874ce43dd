"""Without OpenCASCADE, load_step says which extra to install."""

import builtins

import pytest

import chiaro


def test_missing_opencascade_names_the_extra(monkeypatch):
    real = builtins.__import__

    def no_ocp(name, *args, **kwargs):
        if name == "OCP" or name.startswith("OCP."):
            raise ImportError("No module named 'OCP'")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ocp)
    with pytest.raises(ImportError, match=r"pip install 'chiaro\[step\]'"):
        chiaro.load_step("part.step")
