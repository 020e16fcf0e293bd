"""A model read in Python prints, bounds, predicts and exports what the command line does."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import eqln
from conftest import REPO, run

MODELS = REPO / "generated" / "models"


@pytest.mark.parametrize("name", ["toy", "phi1", "phi2", "phi3", "phi4"])
@pytest.mark.parametrize("fmt", ["latex", "sympy"])
def test_equations_are_what_show_prints(cli, tmp_path, name, fmt):
    path = MODELS / f"{name}.json"
    for digits in (None, 3):
        args = ["show", str(path), "--format", fmt] + ([] if digits is None else ["--digits", "3"])
        # LaTeX and SymPy go to stdout alone (show's notes go to stderr).
        assert eqln.load(path).equations(fmt, digits=digits) == run(cli, *args, cwd=tmp_path).stdout


def test_text_equations_are_shows_first_lines(cli, tmp_path):
    path = MODELS / "phi2.json"
    text = eqln.load(path).equations(digits=3)
    printed = run(cli, "show", str(path), "--digits", "3", cwd=tmp_path).stdout
    assert printed.startswith(text)


@pytest.mark.parametrize("lang", ["c", "rust"])
def test_export_is_what_eqln_export_prints_and_writes(cli, tmp_path, lang):
    path = MODELS / "phi2.json"
    model = eqln.load(path)
    options = ["--derivatives", "--precision", "f32"]
    printed = run(cli, "export", str(path), "--lang", lang, *options, cwd=tmp_path).stdout
    assert model.export(lang, derivatives=True, precision="f32") == printed
    ext = "c" if lang == "c" else "rs"
    run(cli, "export", str(path), "--lang", lang, "-o", f"cli.{ext}", cwd=tmp_path)
    written = model.export(lang, path=tmp_path / f"py.{ext}")
    assert written[-1].endswith(f"py.{ext}")
    cli_text = (tmp_path / f"cli.{ext}").read_text().replace("cli.h", "py.h")
    py_text = (tmp_path / f"py.{ext}").read_text()
    # The C pair's id hashes the header's name too; everything else is the same.
    pair = re.compile(r"0x[0-9a-f]+")
    assert pair.sub("ID", py_text) == pair.sub("ID", cli_text)


def test_predict_on_a_million_points_equals_the_clis_eval(cli, tmp_path):
    """The MSE per demonstration from `predict` equals `eqln eval --json` to round-off, and a
    million broadcast points equal the row-by-row evaluation."""
    model = eqln.load(MODELS / "phi2.json")
    df = eqln.dataset("phi2")
    spec = eqln.task_spec("phi2")
    y = model.predict(df[spec["params"]].to_numpy(), df[spec["time"]].to_numpy())
    err = ((y - df[spec["outputs"]].to_numpy()) ** 2).mean(axis=1)
    mse = [err[(df["demo"] == k).to_numpy()].mean() for k in sorted(df["demo"].unique())]
    report = json.loads(
        run(cli, "eval", str(MODELS / "phi2.json"), "--task", "phi2", "--json", cwd=tmp_path).stdout
    )
    expected = [d["mse"] for d in report["demos"]]
    # Errors of round-off size (the model is the law: MSE near 1e-32) differ at round-off.
    np.testing.assert_allclose(mse, expected, rtol=1e-9, atol=1e-24)

    # A million points as 1000 demonstrations of 1000 steps with zero outputs: `eqln eval`'s
    # MSE per demonstration is then the mean square of the model's outputs there.
    rng = np.random.default_rng(7)
    gamma = rng.uniform(-0.6, 0.6, size=(1000, 1, 2))
    t = np.linspace(0.0, 1.0, 1000)
    big = model.predict(gamma, t)  # (1000, 1000, 3) by broadcasting
    assert big.shape == (1000, 1000, 3)
    rows = np.repeat(np.arange(1000), 1000)
    table = np.column_stack([rows, gamma[rows, 0, 0], gamma[rows, 0, 1], np.tile(t, 1000)])
    csv = tmp_path / "million.csv"
    with open(csv, "w") as f:
        f.write("demo,g1,g2,s,x,y,z\n")
        np.savetxt(f, table, fmt=["%d", "%.17g", "%.17g", "%.17g"], delimiter=",", newline=",0,0,0\n")
    report = json.loads(run(cli, "eval", str(MODELS / "phi2.json"), "--csv", str(csv),
                            "--demo-column", "demo", "--json", cwd=tmp_path).stdout)
    by_eval = np.array([d["mse"] for d in report["demos"]])
    by_predict = (big ** 2).mean(axis=(1, 2))
    np.testing.assert_allclose(by_predict, by_eval, rtol=1e-12, atol=0)


def test_bounds_enclose_the_samples_and_match_show(cli, tmp_path):
    path = MODELS / "phi4.json"
    model = eqln.load(path)
    bounds = model.bounds()
    printed = run(cli, "show", str(path), "--bounds", cwd=tmp_path).stdout
    for name, (lo, hi) in bounds.items():
        assert f"{name} ∈ [{lo:.6f}, {hi:.6f}]" in printed
    g = np.linspace(*model.feature_box[model.params[0]], 50)
    t = np.linspace(*model.time_range, 50)
    y = model.predict(g[:, None], t[None, :])
    for o, name in enumerate(model.outputs):
        lo, hi = bounds[name]
        assert lo <= y[..., o].min() and y[..., o].max() <= hi


def test_the_front_and_picks_follow_show_pareto(cli, tmp_path):
    path = MODELS / "phi1.json"
    model = eqln.load(path)
    front = model.front
    assert sum(row["picked"] for row in front) == len({row["network"] for row in front})
    printed = run(cli, "show", str(path), "--pareto", cwd=tmp_path).stdout
    for row in front:
        assert row["equation"].splitlines()[0] in printed
    simplest = model.pick(0)
    assert simplest.nonzero_parameters <= model.nonzero_parameters
    shown = run(cli, "show", str(path), "--pick", "0", "--format", "latex", cwd=tmp_path).stdout
    assert simplest.equations("latex") == shown
    z = model.outputs[-1]
    shown = run(cli, "show", str(path), "--pick", f"{z}=0", "--format", "latex", cwd=tmp_path)
    assert model.pick(**{z: 0}).equations("latex") == shown.stdout
    with pytest.raises(eqln.ConfigError):
        model.pick(99)
    with pytest.raises(eqln.ConfigError, match="give either"):
        model.pick()


def test_sympy_expressions_evaluate_like_the_model():
    sympy = pytest.importorskip("sympy")
    model = eqln.load(MODELS / "phi1.json")
    exprs = model.sympy()
    g1, s = sympy.symbols("g1 s")
    for o, name in enumerate(model.outputs):
        f = sympy.lambdify((g1, s), exprs[name], "numpy")
        for g, t in [(0.2, 0.1), (0.3, 0.7)]:
            assert abs(float(f(g, t)) - model.predict(g, t)[o]) < 1e-12


def test_notebooks_show_the_equations_typeset():
    model = eqln.load(MODELS / "phi1.json")
    latex = model._repr_latex_()
    assert latex.startswith("$$\\begin{aligned}") and "x(\\gamma_{1}, s)" in latex
    html = model._repr_html_()
    assert "eqln model" in html and "aligned" in html and "<table>" in html
    assert "non-zero parameters" in repr(model)
    assert model.training_box == {"g1": (0.15500000000000003, 0.33)}
    assert set(model.workspace) == {"x", "y", "z"}
