"""`eqln.fit` trains what `eqln train` trains: the same model file, byte for byte."""

from __future__ import annotations

import os

import numpy as np
import pytest

import eqln
from conftest import QUICK_SEARCH, run


def test_fit_on_the_builtin_dataset_writes_the_cli_model_byte_for_byte(cli, quick, tmp_path):
    run(cli, "train", "--task", "phi1", "--config", str(QUICK_SEARCH), "--seed", "3", "-q",
        "-o", "cli.json", cwd=tmp_path)
    model = eqln.fit(eqln.dataset("phi1"), **eqln.task_spec("phi1"), config=quick, seed=3,
                     progress=False)
    model.save(tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()


def test_the_paper_preset_agrees_with_the_cli_too(cli, tmp_path):
    run(cli, "dataset", "--task", "phi4", "-o", "phi4.csv", cwd=tmp_path)
    # The built-in task's paper network differs from a CSV's; give the CSV route's shape to both.
    spec = eqln.task_spec("phi4")
    run(cli, "train", "--csv", "phi4.csv", "--demo-column", "demo", "--params",
        ",".join(spec["params"]), "--time", spec["time"], "--outputs", ",".join(spec["outputs"]),
        "--train-box", ",".join(f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in spec["train_box"].items()),
        "--feature-box", ",".join(f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in spec["feature_box"].items()),
        "--workspace", ",".join(f"{k}={lo!r}:{hi!r}" for k, (lo, hi) in spec["workspace"].items()),
        "--preset", "paper", "--epochs", "30", "--restarts", "2", "--seed", "1", "-q",
        "-o", "csv.json", cwd=tmp_path)
    spec["name"] = "phi4"
    model = eqln.fit(eqln.dataset("phi4"), **spec, preset="paper", epochs=30, restarts=2, seed=1,
                     progress=False)
    assert model.to_json().encode() == (tmp_path / "csv.json").read_bytes()


def test_a_dict_and_a_list_of_arrays_give_the_dataframes_model(quick):
    df = eqln.dataset("toy")
    spec = eqln.task_spec("toy")
    by_frame = eqln.fit(df, **spec, config=quick, progress=False)
    columns = {c: df[c].to_numpy() for c in df.columns}
    by_dict = eqln.fit(columns, **spec, config=quick, progress=False)
    names = spec["params"] + [spec["time"]] + spec["outputs"]
    blocks = [g[names].to_numpy() for _, g in df.groupby("demo", sort=True)]
    listed = dict(spec, demo=None)
    by_list = eqln.fit(blocks, **listed, config=quick, progress=False)
    assert by_frame.to_json() == by_dict.to_json() == by_list.to_json()


def test_progress_reaches_the_callback_and_ends_at_the_total(quick):
    seen = []
    eqln.fit(eqln.dataset("toy"), **eqln.task_spec("toy"), config=quick,
             progress=lambda done, total, best: seen.append((done, total, best)))
    assert seen, "the callback was never called"
    done, total, _ = seen[-1]
    assert total > 0 and done == total, seen[-3:]
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:])), "progress went backwards"


def test_a_model_round_trips_through_its_file_and_pickle(quick, tmp_path):
    import pickle

    model = eqln.fit(eqln.dataset("toy"), **eqln.task_spec("toy"), config=quick, progress=False)
    model.save(tmp_path / "m.json")
    again = eqln.load(tmp_path / "m.json")
    assert again.to_json() == model.to_json()
    assert pickle.loads(pickle.dumps(model)).to_json() == model.to_json()
    g = np.linspace(0.5, 3.0, 7)
    assert np.array_equal(again.predict(g, 1.0), model.predict(g, 1.0))


def test_unknown_overrides_are_refused_by_name():
    with pytest.raises(TypeError, match="epoch"):
        eqln.fit(eqln.dataset("toy"), **eqln.task_spec("toy"), epoch=3)


def test_float64_columns_are_handed_over_without_a_copy():
    from eqln import _numbers

    column = np.linspace(0.0, 1.0, 11)
    assert _numbers("t", column) is column
    frame = eqln.dataset("toy")
    assert np.shares_memory(_numbers("t", frame["t"].to_numpy()), frame["t"].to_numpy())
    strided = np.linspace(0.0, 1.0, 22)[::2]
    assert _numbers("t", strided).flags.c_contiguous  # copied once, to a layout Rust can read


def test_a_tqdm_bar_shows_the_search_to_its_end(quick, capsys):
    if os.environ.get("CI") == "true":
        import tqdm  # noqa: F401  (.ci/run installs it: the bar must be tested there)
    else:
        pytest.importorskip("tqdm", reason="SKIPPED LOUDLY: tqdm is not installed")
    eqln.fit(eqln.dataset("toy"), **eqln.task_spec("toy"), config=quick, progress=True)
    err = capsys.readouterr().err
    assert "eqln default" in err and "candidate" in err, err[-500:]
    done = [line for line in err.replace("\r", "\n").splitlines() if "100%" in line]
    assert done, err[-500:]
