"""Throughput of `Model.predict` against numpy evaluating the same printed expression.

    python3 python/bench/predict_throughput.py [MODEL ...]

For each model (default: the committed Φ1–Φ4), evaluates 10⁶ points with `Model.predict`
(native, in parallel over the machine's cores, GIL released) and with numpy on the SymPy
script `Model.equations("sympy")` prints, lambdified; prints the best of 5 runs of each and
their largest difference. A benchmark, not a test: run it on a quiet machine.
"""

from __future__ import annotations

import pathlib
import sys
import time

import numpy as np

import eqln

REPO = pathlib.Path(__file__).resolve().parents[2]
N = 1_000_000


def best_of(f, runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    return min(times), out


def main(paths):
    import sympy

    rng = np.random.default_rng(0)
    print(f"{'model':<8} {'predict':>12} {'numpy':>12} {'ratio':>7} {'max |diff|':>11}")
    for path in paths:
        model = eqln.load(path)
        box = model.feature_box
        gamma = np.column_stack([rng.uniform(lo, hi, N) for lo, hi in box.values()])
        t = rng.uniform(*model.time_range, N)
        exprs = model.sympy()
        symbols = sympy.symbols(" ".join(model.params + [model.time]))
        symbols = symbols if isinstance(symbols, tuple) else (symbols,)
        funcs = [sympy.lambdify(symbols, exprs[o], "numpy") for o in model.outputs]
        columns = [gamma[:, i] for i in range(gamma.shape[1])] + [t]

        def by_numpy():
            return np.column_stack([np.broadcast_to(f(*columns), (N,)) for f in funcs])

        native_s, native = best_of(lambda: model.predict(gamma, t))
        numpy_s, numeric = best_of(by_numpy)
        diff = np.abs(native - numeric).max()
        name = pathlib.Path(path).stem
        print(f"{name:<8} {N / native_s / 1e6:>8.1f} M/s {N / numpy_s / 1e6:>8.1f} M/s "
              f"{numpy_s / native_s:>6.1f}x {diff:>11.2e}")


if __name__ == "__main__":
    given = sys.argv[1:] or [str(REPO / "generated" / "models" / f"phi{k}.json") for k in range(1, 5)]
    main(given)
