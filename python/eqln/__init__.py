"""eqln: learn a robot skill from a few demonstrations as a small set of equations (TP-EQLN),
and compile them into dependency-free Rust and C for the robot's controller.

    >>> import eqln
    >>> model = eqln.fit(eqln.dataset("phi1"), **eqln.task_spec("phi1"))   # doctest: +SKIP
    >>> print(model.equations(digits=3))                                    # doctest: +SKIP
    >>> model.export("c", path="traj.c")                                    # doctest: +SKIP

This package is a thin layer over the Rust crates the ``eqln`` command line uses: ``fit``
runs the same search (or the paper's trainer) on the same checks of the demonstrations, and a
model trained here with a seed is byte for byte the model ``eqln train`` writes with that seed.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _eqln, errors
from .errors import (
    ConfigError,
    DataError,
    Error,
    ExportError,
    FileError,
    ModelFileError,
    TrainingError,
)
from ._progress import progress_callback

__version__: str = _eqln.__version__

Range = Tuple[float, float]
Boxes = Mapping[str, Range]

# The keyword overrides `fit` takes, as the CLI's flags of the same names.
_OVERRIDES = ("epochs", "batch_size", "restarts", "lr", "l1")


def _ranges(name: str, given: Optional[Boxes]) -> Optional[List[Tuple[str, float, float]]]:
    if given is None:
        return None
    if not isinstance(given, Mapping):
        raise ConfigError(f"{name}: expected a dict of name -> (lo, hi), got {type(given).__name__}")
    out = []
    for key, value in given.items():
        try:
            lo, hi = value
            out.append((str(key), float(lo), float(hi)))
        except (TypeError, ValueError):
            raise ConfigError(f"{name}: `{key}`: expected (lo, hi), got {value!r}") from None
    return out


def _numbers(name: str, values: Any) -> Any:
    """A column as float64, contiguous: the caller's own memory when it already is."""
    try:
        array = np.ascontiguousarray(np.asarray(values, dtype=np.float64))
    except (TypeError, ValueError):
        return None
    if array.ndim != 1:
        raise DataError(f"column `{name}`: expected one value per row, got shape {array.shape}")
    return array


def _labels(values: Any) -> List[str]:
    return [str(v) for v in values]


def _columns(
    demos: Any, params: Sequence[str], time: str, outputs: Sequence[str], demo: Optional[str]
) -> Tuple[List[Tuple[str, Any]], Optional[str], str]:
    """The demonstrations as `(name, column)` pairs, the demonstration column, and the table's
    name for errors."""
    if isinstance(demos, (list, tuple)):
        # One 2-D array per demonstration: columns are the parameters, time, then the outputs.
        names = list(params) + [time] + list(outputs)
        blocks = []
        for k, block in enumerate(demos):
            array = np.asarray(block, dtype=np.float64)
            if array.ndim != 2 or array.shape[1] != len(names):
                raise DataError(
                    f"demos[{k}]: expected a 2-D array of {len(names)} columns "
                    f"({', '.join(names)}), got shape {array.shape}"
                )
            blocks.append(array)
        if not blocks:
            raise DataError("demos: no demonstrations")
        stacked = np.concatenate(blocks, axis=0)
        ids = [str(k) for k, b in enumerate(blocks) for _ in range(b.shape[0])]
        columns = [("demo", ids)] + [
            (n, np.ascontiguousarray(stacked[:, i])) for i, n in enumerate(names)
        ]
        return columns, "demo", "demos"
    items: Iterable[Tuple[Any, Any]]
    if hasattr(demos, "columns") and hasattr(demos, "__getitem__"):  # a pandas DataFrame
        items = ((c, demos[c].to_numpy()) for c in demos.columns)
        origin = "DataFrame"
    elif isinstance(demos, Mapping):
        items = demos.items()
        origin = "demos"
    else:
        raise TypeError(
            "demos: expected a pandas DataFrame, a dict of 1-D arrays, or a list of per-"
            f"demonstration 2-D arrays; got {type(demos).__name__}"
        )
    columns = []
    for key, values in items:
        name = str(key)
        column = None if name == demo else _numbers(name, values)
        columns.append((name, column if column is not None else _labels(values)))
    return columns, demo, origin


def fit(
    demos: Any,
    params: Sequence[str],
    time: str,
    outputs: Sequence[str],
    feature_box: Optional[Boxes] = None,
    train_box: Optional[Boxes] = None,
    workspace: Optional[Boxes] = None,
    preset: str = "default",
    seed: int = 0,
    *,
    demo: Optional[str] = None,
    name: str = "demos",
    layers: Optional[int] = None,
    units: Optional[int] = None,
    networks: Optional[str] = None,
    config: Optional[Union[Mapping[str, Any], str, os.PathLike]] = None,
    time_budget: Optional[float] = None,
    progress: Union[bool, Callable[[int, int, Optional[float]], Any], None] = None,
    **overrides: Any,
) -> "Model":
    """Learns a model from demonstrations, as ``eqln train --csv`` does.

    Args:
        demos: a pandas DataFrame or a dict of 1-D arrays (one row per time sample, named
            columns), or a list of 2-D arrays, one per demonstration, whose columns are
            ``params``, ``time`` and ``outputs`` in that order.
        params: the task-parameter columns (γ), in network input order.
        time: the time column.
        outputs: the output columns.
        feature_box: ``{param: (lo, hi)}``; default: the span of the demonstrations and the
            training box.
        train_box: ``{param: (lo, hi)}``; demonstrations outside it are held back for
            evaluation. Default: every demonstration trains.
        workspace: ``{output: (lo, hi)}`` for the paper's workspace penalty; default: none.
        preset: ``"default"`` (eqln's structure search) or ``"paper"`` (the paper's trainer).
        seed: seed of all training randomness.
        demo: the column naming each row's demonstration; default: a new demonstration
            starts whenever the task parameters change.
        name: the task's name, recorded in the model file.
        layers, units: restrict the search to this shape (the paper preset: its network).
        networks: output groups, one network each, e.g. ``"x,y;z"``.
        config: a dict (or JSON text, or a JSON file's path) whose keys override the preset's
            configuration, as ``--config FILE``.
        time_budget: seconds after which the search stops and returns its best model.
        progress: ``True`` for a tqdm bar, ``False`` for none, a callable
            ``(done, total, best)``, or ``None``: a bar when tqdm is installed.
        **overrides: ``epochs``, ``batch_size``, ``restarts``, ``lr``, ``l1``, as the flags.

    Returns:
        the trained :class:`Model`.

    Raises:
        DataError: a missing column, a value that is not finite, a shape mismatch, time
            that does not increase within a demonstration, a bad box (all ``ValueError``).
        ConfigError: an unknown preset or a bad configuration value (``ValueError``).
        KeyboardInterrupt: on Ctrl-C, within a second while networks train; while the
            closed forms are fitted, once the fit under way ends (Ctrl-C 1.5 s into Φ3's
            search stopped it 1.9–2.9 s later). Nothing is written.
    """
    unknown = sorted(set(overrides) - set(_OVERRIDES))
    if unknown:
        raise TypeError(
            f"fit() got unexpected keyword arguments {unknown}; overrides are {list(_OVERRIDES)}"
        )
    columns, demo_column, origin = _columns(demos, params, time, outputs, demo)
    config_json: Optional[str]
    if config is None:
        config_json = None
    elif isinstance(config, Mapping):
        config_json = json.dumps(dict(config))
    elif isinstance(config, os.PathLike) or (isinstance(config, str) and os.path.isfile(config)):
        with open(config, encoding="utf-8") as f:
            config_json = f.read()
    else:
        config_json = str(config)
    with progress_callback(progress, preset) as callback:
        native = _eqln.fit_table(
            columns,
            params=list(params),
            time=time,
            outputs=list(outputs),
            demo=demo_column,
            name=name,
            origin=origin,
            train_box=_ranges("train_box", train_box),
            feature_box=_ranges("feature_box", feature_box),
            workspace=_ranges("workspace", workspace),
            preset=preset,
            layers=layers,
            units=units,
            networks=networks,
            config_json=config_json,
            seed=seed,
            time_budget=time_budget,
            progress=callback,
            **overrides,
        )
    return Model(native)


def load(path: Union[str, os.PathLike]) -> "Model":
    """Loads a model file (as written by ``eqln train`` or :meth:`Model.save`)."""
    return Model(_eqln.load(os.fspath(path)), os.path.basename(os.fspath(path)))


def loads(text: str) -> "Model":
    """A model from the text of a model file."""
    return Model(_eqln.from_json(text))


def task_spec(name: str) -> Dict[str, Any]:
    """``fit``'s arguments for the built-in task ``name`` (toy, phi1 … phi4): its columns, the
    paper's training and feature boxes, its workspace and its name, so that
    ``fit(dataset(name), **task_spec(name))`` trains on what ``eqln train --task NAME`` does."""
    return dict(_eqln.builtin_task(name)[1])


def dataset(name: str) -> Any:
    """The demonstrations of the built-in task ``name`` (toy, phi1 … phi4) as a pandas
    DataFrame (a dict of arrays when pandas is absent): one row per time sample, with the
    columns ``demo``, the task parameters, time and the outputs, as ``eqln dataset`` writes."""
    columns = _eqln.builtin_task(name)[0]
    try:
        import pandas as pd
    except ImportError:
        return {k: np.asarray(v) for k, v in columns.items()}
    return pd.DataFrame(columns)


class Model:
    """A trained TP-EQLN model: named task parameters, time and outputs, and the equations
    that map them. Evaluate it with :meth:`predict`, read it with :meth:`equations`, ship it
    with :meth:`export`."""

    def __init__(self, native: Any, source: Optional[str] = None) -> None:
        self._native = native
        # The model file's name, which generated code names in its comment.
        self._source = source

    # --- what it is -------------------------------------------------------------------
    @property
    def params(self) -> List[str]:
        """Task-parameter names, in input order."""
        return list(self._native.params)

    @property
    def time(self) -> str:
        """The time input's name."""
        return str(self._native.time)

    @property
    def outputs(self) -> List[str]:
        """Output names."""
        return list(self._native.outputs)

    @property
    def feature_box(self) -> Dict[str, Range]:
        """``{param: (lo, hi)}``: the region the model is meant for."""
        return dict(zip(self.params, self._native.domain()[0]))

    @property
    def training_box(self) -> Dict[str, Range]:
        """``{param: (lo, hi)}``: where its training demonstrations lie."""
        return dict(zip(self.params, self._native.domain()[1]))

    @property
    def time_range(self) -> Range:
        """``(lo, hi)`` of time."""
        return tuple(self._native.domain()[2])  # type: ignore[return-value]

    @property
    def workspace(self) -> Optional[Dict[str, Range]]:
        """``{output: (lo, hi)}`` workspace bounds, if the model has them."""
        ws = self._native.workspace()
        return None if ws is None else dict(zip(self.outputs, ws))

    @property
    def nonzero_parameters(self) -> int:
        """Parameters that are not exactly zero."""
        return int(self._native.nonzero_count())

    # --- evaluating -------------------------------------------------------------------
    def predict(self, gamma: Any, t: Any) -> np.ndarray:
        """Every output at ``(gamma, t)``, vectorised with numpy broadcasting.

        ``gamma`` has the task parameters on its last axis (a scalar or an array without that
        axis when there is one parameter); ``t`` is broadcast against the rest. The result
        has the broadcast shape with the outputs on a last axis.
        """
        k = len(self.params)
        g = np.asarray(gamma, dtype=np.float64)
        if k == 1 and (g.ndim == 0 or g.shape[-1] != 1):
            g = g[..., np.newaxis]
        if g.ndim == 0 or g.shape[-1] != k:
            raise DataError(
                f"gamma: expected the {k} task parameters [{', '.join(self.params)}] on its "
                f"last axis, got shape {g.shape}"
            )
        tt = np.asarray(t, dtype=np.float64)
        try:
            shape = np.broadcast_shapes(g.shape[:-1], tt.shape)
        except ValueError:
            raise DataError(
                f"gamma of shape {g.shape} (parameters on the last axis) and t of shape "
                f"{tt.shape} do not broadcast"
            ) from None
        g2 = np.ascontiguousarray(np.broadcast_to(g, shape + (k,)).reshape(-1, k))
        t1 = np.ascontiguousarray(np.broadcast_to(tt, shape).reshape(-1))
        out = self._native.predict(g2, t1)
        return out.reshape(shape + (len(self.outputs),))

    def bounds(self, region: Optional[Boxes] = None) -> Dict[str, Range]:
        """A guaranteed enclosure ``{output: (lo, hi)}`` of every output over ``region``
        (``{input: (lo, hi)}``; default the feature box and time range), as
        ``eqln show --bounds`` computes it."""
        return dict(zip(self.outputs, self._native.bounds(_ranges("region", region))))

    # --- reading ----------------------------------------------------------------------
    def equations(
        self,
        format: str = "text",
        digits: Optional[int] = None,
        snap: bool = True,
        region: Optional[Boxes] = None,
    ) -> str:
        """The equations as ``eqln show`` prints them (without its notes).

        Args:
            format: ``"text"``, ``"latex"`` or ``"sympy"`` (a Python script).
            digits: significant digits per constant; ``None`` prints every digit.
            snap: name recognised constants (π/2, √2, 0.15) found within 1e-13.
            region: ``{input: (lo, hi)}`` for the rounding check; default the feature box.
        """
        return self._native.equations(format, digits, snap, _ranges("region", region))

    def sympy(self, digits: Optional[int] = None) -> Dict[str, Any]:
        """The equations as SymPy expressions, ``{output: expression}`` (needs sympy)."""
        try:
            import sympy  # noqa: F401
        except ImportError:
            raise ImportError("Model.sympy() needs sympy: pip install sympy") from None
        namespace: Dict[str, Any] = {}
        exec(self.equations("sympy", digits=digits), namespace)  # our own printer's script
        return dict(zip(self.outputs, namespace["outputs"]))

    @property
    def front(self) -> List[Dict[str, Any]]:
        """The Pareto front of every network (a model from the default search): one dict per
        candidate, simplest first, with ``network``, ``outputs``, ``k``, ``picked``,
        ``complexity``, ``score``, ``edge_mse``, ``level_mse``, ``steps_mse``,
        ``training_mse``, ``family``, ``l1`` and its ``equation`` (3 digits)."""
        return [dict(row) for row in self._native.front()]

    def pick(self, k: Optional[int] = None, **per_output: int) -> "Model":
        """The model with other front candidates: ``pick(k)`` takes the k-th simplest of
        every network, ``pick(z=2)`` the third simplest of the network producing ``z``."""
        if (k is None) == (not per_output):
            raise ConfigError("pick: give either k or OUTPUT=K keywords")
        spec = str(k) if k is not None else ",".join(f"{o}={v}" for o, v in per_output.items())
        return Model(self._native.pick(spec))

    # --- shipping ---------------------------------------------------------------------
    def export(
        self,
        lang: str = "c",
        path: Union[str, os.PathLike, None] = None,
        *,
        precision: str = "f64",
        math: str = "std",
        derivatives: bool = False,
        clamp: bool = False,
        header_only: bool = False,
        name: str = "traj",
    ) -> Union[str, List[str]]:
        """The model as dependency-free code, as ``eqln export`` writes it.

        Without ``path``, returns the text ``eqln export`` prints (for C: the header, a blank
        line, then the source). With ``path``, writes the file (for C also its header beside
        it as ``.h``) atomically and returns the paths written.

        Args:
            lang: ``"rust"`` or ``"c"``.
            precision: ``"f64"`` or ``"f32"``.
            math: ``"std"`` (the platform's) or ``"builtin"`` (self-contained, no libm).
            derivatives: also emit exact first and second time derivatives.
            clamp: saturate outputs to the workspace bounds.
            header_only: C only: one header of ``static inline`` definitions.
            name: the generated function's name.
        """
        target = None if path is None else os.fspath(path)
        main, header = self._native.export(
            lang,
            name=name,
            precision=precision,
            math=math,
            derivatives=derivatives,
            clamp=clamp,
            header_only=header_only,
            model_name=self._source or "model.json",
            path=target,
        )
        if target is None:
            return main if header is None else header + "\n" + main
        if header is None:
            return [target]
        return [os.path.splitext(target)[0] + ".h", target]

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Writes the model file (atomically: the old file or the new, never half of one)."""
        self._native.save(os.fspath(path))
        self._source = os.path.basename(os.fspath(path))

    def to_json(self) -> str:
        """The model file's text."""
        return str(self._native.to_json())

    # --- notebooks --------------------------------------------------------------------
    def __repr__(self) -> str:
        return (
            f"<eqln.Model {', '.join(self.outputs)} of ({', '.join(self.params)}, {self.time}): "
            f"{self.nonzero_parameters} non-zero parameters>"
        )

    def __str__(self) -> str:
        return self.equations(digits=4)

    def _repr_latex_(self) -> str:
        body = self.equations("latex", digits=4).strip()
        return "$$\\begin{aligned}\n" + body + "\n\\end{aligned}$$"

    def _repr_html_(self) -> str:
        import html

        rows = "".join(
            f"<tr><td>{html.escape(p)}</td><td>[{lo:g}, {hi:g}]</td></tr>"
            for p, (lo, hi) in self.feature_box.items()
        )
        return (
            f"<div><b>eqln model</b>: {html.escape(', '.join(self.outputs))} of "
            f"({html.escape(', '.join(self.params))}, {html.escape(self.time)}), "
            f"{self.nonzero_parameters} non-zero parameters"
            f"<br>{html.escape(self._repr_latex_())}"
            f"<table><tr><th>parameter</th><th>feature box</th></tr>{rows}</table></div>"
        )

    def __reduce__(self) -> Any:
        return (loads, (self.to_json(),))


from .sklearn import EqlnRegressor  # noqa: E402  (needs Model and fit)

__all__ = [
    "fit",
    "load",
    "loads",
    "dataset",
    "task_spec",
    "Model",
    "EqlnRegressor",
    *errors.__all__,
]
