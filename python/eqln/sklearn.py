"""``EqlnRegressor``: eqln as a scikit-learn estimator.

``X`` holds the task parameters and, in its last column, time; ``y`` the outputs (one column
or several). Rows are grouped into demonstrations by ``groups`` (one label per row), or, when
it is absent, by equal task parameters. Row order does not matter (``train_test_split``
shuffles): each demonstration's rows are taken in order of time. Each demonstration needs at
least two rows with distinct times: TP-EQLN learns from demonstrations, not from scattered
samples, which is why scikit-learn's generic checks that fit on random rows do not apply
(docs/python.md lists them).
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

try:
    from sklearn.base import BaseEstimator, RegressorMixin
    from sklearn.utils.validation import check_is_fitted, validate_data

    _HAVE_SKLEARN = True
except ImportError:  # the estimator needs scikit-learn; the rest of eqln does not
    BaseEstimator = object  # type: ignore[misc,assignment]
    RegressorMixin = object  # type: ignore[misc,assignment]
    _HAVE_SKLEARN = False


def _names(given: Any, count: int, fallback: Sequence[str]) -> List[str]:
    """Column names a model can carry: the caller's when each is an identifier, else
    ``fallback``."""
    if given is not None:
        names = [str(n) for n in given]
        if len(names) == count and all(n.isidentifier() for n in names) and len(set(names)) == count:
            return names
    return list(fallback)


class EqlnRegressor(RegressorMixin, BaseEstimator):  # type: ignore[misc,valid-type]
    """TP-EQLN as a scikit-learn regressor.

    Args:
        n_params: how many leading columns of ``X`` are task parameters (default: all but
            the last, which is time).
        preset, seed, feature_box, train_box, workspace, layers, units, config, time_budget,
        epochs, restarts, progress: as :func:`eqln.fit`; boxes are keyed by the column names
            (a DataFrame's, or ``g1 … gk`` and ``t``; outputs ``y`` or ``y1 … yd``).

    Attributes:
        model_: the fitted :class:`eqln.Model`.
        n_features_in_, feature_names_in_: as scikit-learn defines them.
    """

    def __init__(
        self,
        n_params: Optional[int] = None,
        preset: str = "default",
        seed: int = 0,
        feature_box: Optional[Mapping[str, Any]] = None,
        train_box: Optional[Mapping[str, Any]] = None,
        workspace: Optional[Mapping[str, Any]] = None,
        layers: Optional[int] = None,
        units: Optional[int] = None,
        config: Optional[Any] = None,
        time_budget: Optional[float] = None,
        epochs: Optional[int] = None,
        restarts: Optional[int] = None,
        progress: Any = False,
    ) -> None:
        if not _HAVE_SKLEARN:
            raise ImportError("EqlnRegressor needs scikit-learn: pip install scikit-learn")
        self.n_params = n_params
        self.preset = preset
        self.seed = seed
        self.feature_box = feature_box
        self.train_box = train_box
        self.workspace = workspace
        self.layers = layers
        self.units = units
        self.config = config
        self.time_budget = time_budget
        self.epochs = epochs
        self.restarts = restarts
        self.progress = progress

    def _split(self, width: int) -> int:
        k = width - 1 if self.n_params is None else int(self.n_params)
        if not 0 <= k <= width - 1:
            from .errors import ConfigError

            raise ConfigError(
                f"n_params={self.n_params}: X has {width} columns, and its last one is time"
            )
        return k

    def fit(self, X: Any, y: Any, groups: Any = None) -> "EqlnRegressor":
        """Learns the model from demonstrations: ``X`` is ``(n, params + 1)`` with time last,
        ``y`` is ``(n,)`` or ``(n, outputs)``, ``groups`` labels each row's demonstration."""
        from . import fit

        columns = getattr(X, "columns", None)
        y_columns = getattr(y, "columns", None)
        X, y = validate_data(self, X, y, multi_output=True, y_numeric=True)
        self._y_1d = y.ndim == 1
        Y = y.reshape(-1, 1) if self._y_1d else y
        k = self._split(X.shape[1])
        inputs = _names(columns, X.shape[1], [f"g{i + 1}" for i in range(k)] + ["t"])
        outputs = _names(
            y_columns,
            Y.shape[1],
            ["y"] if Y.shape[1] == 1 else [f"y{i + 1}" for i in range(Y.shape[1])],
        )
        if groups is None:
            labels = [repr(tuple(row)) for row in X[:, :k].tolist()]
        else:
            labels = [str(g) for g in np.asarray(groups).reshape(-1)]
            if len(labels) != X.shape[0]:
                from .errors import DataError

                raise DataError(f"groups: {len(labels)} labels for {X.shape[0]} rows of X")
        # Each demonstration's rows in order of time, wherever they stand in X.
        ids = {label: i for i, label in enumerate(dict.fromkeys(labels))}
        order = np.lexsort((X[:, k], np.array([ids[label] for label in labels], dtype=np.int64)))
        X, Y = X[order], Y[order]
        demo = "__demo__"
        table: Dict[str, Any] = {demo: [labels[i] for i in order]}
        table.update({n: X[:, i] for i, n in enumerate(inputs)})
        table.update({n: Y[:, i] for i, n in enumerate(outputs)})
        overrides = {
            key: value
            for key, value in (("epochs", self.epochs), ("restarts", self.restarts))
            if value is not None
        }
        self.model_ = fit(
            table,
            params=inputs[:k],
            time=inputs[k],
            outputs=outputs,
            feature_box=self.feature_box,
            train_box=self.train_box,
            workspace=self.workspace,
            preset=self.preset,
            seed=self.seed,
            demo=demo,
            name="sklearn",
            layers=self.layers,
            units=self.units,
            config=self.config,
            time_budget=self.time_budget,
            progress=self.progress,
            **overrides,
        )
        return self

    def predict(self, X: Any) -> np.ndarray:
        """The outputs at each row of ``X``: ``(n,)`` when ``y`` was one column, else
        ``(n, outputs)``."""
        check_is_fitted(self, "model_")
        X = validate_data(self, X, reset=False)
        k = self._split(X.shape[1])
        out = self.model_.predict(X[:, :k], X[:, k])
        return out[:, 0] if self._y_1d else out

    def equations(self, **kwargs: Any) -> str:
        """The fitted model's equations (see :meth:`eqln.Model.equations`)."""
        check_is_fitted(self, "model_")
        return self.model_.equations(**kwargs)

    def __sklearn_tags__(self) -> Any:
        tags = super().__sklearn_tags__()
        tags.target_tags.multi_output = True
        tags.target_tags.single_output = True
        return tags
