"""`EqlnRegressor` is a scikit-learn estimator: fit on demonstrations, predict, score, clone;
and the generic checks pass except those that fit on random rows, which are not
demonstrations (each listed here and in docs/python.md)."""

from __future__ import annotations

import numpy as np
import pytest

import eqln

sklearn = pytest.importorskip("sklearn")
from sklearn.base import clone  # noqa: E402
from sklearn.model_selection import train_test_split  # noqa: E402

# Generic checks that fit on random rows: every row its own task parameters, so every
# "demonstration" has one time step, and TP-EQLN refuses it ("fewer than two time steps").
FITS_ON_RANDOM_ROWS = {
    "check_fit_score_takes_y", "check_estimators_overwrite_params",
    "check_dont_overwrite_parameters", "check_estimators_fit_returns_self",
    "check_readonly_memmap_input", "check_n_features_in_after_fitting",
    "check_estimators_dtypes", "check_dtype_object", "check_pipeline_consistency",
    "check_estimators_nan_inf", "check_estimators_pickle", "check_f_contiguous_array_estimator",
    "check_regressors_train", "check_regressor_data_not_an_array", "check_regressor_multioutput",
    "check_regressors_no_decision_function", "check_supervised_y_2d", "check_regressors_int",
    "check_methods_sample_order_invariance", "check_methods_subset_invariance",
    "check_dict_unchanged", "check_fit_idempotent", "check_fit_check_is_fitted",
    "check_n_features_in", "check_fit2d_predict1d",
    # Expects the refusal of negative X to say so; ours says the rows are not demonstrations.
    "check_positive_only_tag_during_fit",
    # Expects the refusal of one sample to say "1 sample"; ours says "fewer than two time steps".
    "check_fit2d_1sample",
}


def quick_estimator(quick, **kw):
    return eqln.EqlnRegressor(config=quick, progress=False, **kw)


def phi1_rows():
    df = eqln.dataset("phi1")
    spec = eqln.task_spec("phi1")
    lo, hi = spec["train_box"]["g1"]
    inside = df[(df["g1"] >= lo) & (df["g1"] <= hi)]
    return inside[["g1", "s"]], inside[["x", "y", "z"]], inside["demo"].to_numpy()


def test_fit_predict_score_on_shuffled_demonstrations(quick):
    X, y, groups = phi1_rows()
    Xs, _, ys, _, gs, _ = train_test_split(X, y, groups, test_size=0.01, random_state=0)
    est = quick_estimator(quick).fit(Xs, ys, groups=gs)
    assert est.model_.params == ["g1"] and est.model_.outputs == ["x", "y", "z"]
    assert est.n_features_in_ == 2 and list(est.feature_names_in_) == ["g1", "s"]
    pred = est.predict(X)
    assert pred.shape == (len(X), 3)
    np.testing.assert_array_equal(pred, est.model_.predict(X["g1"].to_numpy(), X["s"].to_numpy()))
    assert est.score(X, y) > 0.99
    assert "x = " in est.equations(digits=3)
    # Without groups, rows are grouped by equal task parameters: the same demonstrations.
    by_gamma = quick_estimator(quick).fit(Xs, ys)
    np.testing.assert_allclose(by_gamma.predict(X), pred, rtol=0, atol=1e-12)


def test_one_output_predicts_a_vector_and_arrays_get_generic_names(quick):
    X, y, groups = phi1_rows()
    est = quick_estimator(quick).fit(X.to_numpy(), y["x"].to_numpy(), groups=groups)
    assert est.predict(X.to_numpy()).shape == (len(X),)
    assert est.model_.params == ["g1"] and est.model_.time == "t" and est.model_.outputs == ["y"]


def test_params_clone_and_set_params(quick):
    est = quick_estimator(quick, seed=4, epochs=30)
    assert est.get_params()["seed"] == 4
    twin = clone(est)
    assert twin.get_params() == est.get_params() and twin is not est
    twin.set_params(seed=5)
    assert twin.seed == 5 and est.seed == 4
    X, y, groups = phi1_rows()
    with pytest.raises(eqln.DataError, match="groups: 3 labels"):
        est.fit(X, y, groups=groups[:3])


def test_the_generic_checks_pass_but_those_that_fit_random_rows(quick):
    from sklearn.utils.estimator_checks import check_estimator

    results = check_estimator(quick_estimator(quick, epochs=20, restarts=1), on_fail=None)
    failed = {r["check_name"] for r in results if r["status"] == "failed"}
    passed = {r["check_name"] for r in results if r["status"] == "passed"}
    assert failed <= FITS_ON_RANDOM_ROWS, failed - FITS_ON_RANDOM_ROWS
    # The list stays honest: a check that starts passing is taken off it.
    assert not (FITS_ON_RANDOM_ROWS & passed), FITS_ON_RANDOM_ROWS & passed
    for r in results:
        if r["status"] == "failed" and r["check_name"] not in {
            "check_positive_only_tag_during_fit", "check_fit2d_1sample"
        }:
            assert "time step" in str(r["exception"]) or "does not increase" in str(r["exception"]), r
    assert len(passed) >= 20
