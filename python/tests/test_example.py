"""The notebook-style example runs as written (with the test suite's short search)."""

from __future__ import annotations

import runpy

import eqln
from conftest import REPO


def test_the_phi1_example_fits_shows_and_exports(quick, tmp_path, monkeypatch, capsys):
    real_fit = eqln.fit
    monkeypatch.setattr(eqln, "fit", lambda *a, **kw: real_fit(*a, **kw, config=quick, progress=False))
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(REPO / "python" / "examples" / "phi1_notebook.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert "x = " in out and "extrapolation MSE" in out
    assert (tmp_path / "traj.c").exists() and (tmp_path / "traj.h").exists()
    assert eqln.load(tmp_path / "phi1.json").outputs == ["x", "y", "z"]
