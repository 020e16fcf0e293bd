"""Bad input raises a Python exception that names the place; none crashes the interpreter."""

from __future__ import annotations

import numpy as np
import pytest

import eqln


def frame():
    return eqln.dataset("toy")


SPEC = dict(params=["g"], time="t", outputs=["f"], demo="demo", progress=False, epochs=5)


def test_a_missing_column_lists_the_columns_there_are():
    with pytest.raises(eqln.DataError, match=r"column `h`: no such column; the table has: demo, g, t, f"):
        eqln.fit(frame(), **dict(SPEC, params=["h"]))


def test_a_nan_names_its_row_and_column():
    df = frame()
    df.loc[17, "f"] = np.nan
    with pytest.raises(ValueError, match=r"DataFrame: row 17, column `f`: `NaN` is not finite"):
        eqln.fit(df, **SPEC)


def test_an_infinite_time_and_a_text_cell_are_refused():
    df = frame()
    df["t"] = df["t"].astype(float)
    df.loc[3, "t"] = np.inf
    with pytest.raises(eqln.DataError, match=r"row 3, column `t`: `inf` is not finite"):
        eqln.fit(df, **SPEC)
    df = frame().astype({"f": object})
    df.loc[5, "f"] = "oops"
    with pytest.raises(eqln.DataError, match=r"column `f`: holds labels, not numbers"):
        eqln.fit(df, **SPEC)


def test_columns_of_different_lengths_are_a_shape_mismatch():
    columns = {c: frame()[c].to_numpy() for c in ["demo", "g", "t", "f"]}
    columns["f"] = columns["f"][:-1]
    with pytest.raises(eqln.DataError, match=r"column `f`: has \d+ rows, the time column `t` has \d+"):
        eqln.fit(columns, **SPEC)
    with pytest.raises(eqln.DataError, match=r"demos\[1\]: expected a 2-D array of 3 columns"):
        eqln.fit([np.zeros((4, 3)), np.zeros((4, 2))], **dict(SPEC, demo=None))


def test_time_that_does_not_rise_names_the_row():
    df = frame()
    df.loc[4, "t"] = df.loc[2, "t"]
    with pytest.raises(eqln.DataError, match=r"row 4, column `t`: time .* does not increase"):
        eqln.fit(df, **SPEC)


def test_a_bad_box_says_what_is_wrong():
    with pytest.raises(eqln.DataError, match=r"train_box `g=2:1`: 2 is above 1"):
        eqln.fit(frame(), **SPEC, train_box={"g": (2, 1)})
    with pytest.raises(eqln.DataError, match=r"feature_box `q=0:1`: `q` is not one of g"):
        eqln.fit(frame(), **SPEC, feature_box={"q": (0, 1)})
    with pytest.raises(eqln.DataError, match=r"training box of `g` .* is not inside its feature box"):
        eqln.fit(frame(), **SPEC, train_box={"g": (0, 9)}, feature_box={"g": (0, 1)})
    with pytest.raises(eqln.DataError, match=r"workspace: no bounds for output `f`"):
        eqln.fit(frame(), **SPEC, workspace={})
    with pytest.raises(eqln.ConfigError, match=r"train_box: `g`: expected \(lo, hi\)"):
        eqln.fit(frame(), **SPEC, train_box={"g": 3})


def test_bad_settings_are_config_errors():
    with pytest.raises(eqln.ConfigError, match="unknown preset `fast`"):
        eqln.fit(frame(), **dict(SPEC, epochs=None), preset="fast")
    with pytest.raises(ValueError, match="epochs: 0 must be"):
        eqln.fit(frame(), **dict(SPEC, epochs=0))
    with pytest.raises(eqln.ConfigError, match=r"at space\.l1"):
        eqln.fit(frame(), **SPEC, config={"space": {"l1": "many"}})


def test_a_bad_model_file_names_file_and_place(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "eqln-model", "version": 1,')
    with pytest.raises(eqln.ModelFileError, match=r"bad.json:1:\d+"):
        eqln.load(bad)
    with pytest.raises(eqln.FileError, match="missing.json"):
        eqln.load(tmp_path / "missing.json")
    with pytest.raises(OSError):
        eqln.load(tmp_path / "missing.json")


def test_predict_refuses_shapes_that_do_not_fit():
    model = eqln.load(eqln_model("phi2"))
    with pytest.raises(eqln.DataError, match=r"the 2 task parameters \[g1, g2\] on its last axis"):
        model.predict(np.zeros((5, 3)), 0.5)
    with pytest.raises(eqln.DataError, match="do not broadcast"):
        model.predict(np.zeros((5, 2)), np.zeros(4))


def test_export_options_are_checked(tmp_path):
    model = eqln.load(eqln_model("phi2"))
    with pytest.raises(eqln.ConfigError, match="lang `go`"):
        model.export("go")
    with pytest.raises(eqln.ExportError, match="no workspace bounds|workspace"):
        eqln.load(eqln_model("toy")).export("c", clamp=True)
    with pytest.raises(eqln.ExportError, match="needs a name other than its header"):
        model.export("c", path=tmp_path / "traj.h")
    assert not list(tmp_path.iterdir()), "a refused export left a file behind"


def eqln_model(name: str) -> str:
    from conftest import REPO

    return str(REPO / "generated" / "models" / f"{name}.json")
