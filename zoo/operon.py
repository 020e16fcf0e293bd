#!/usr/bin/env python3
"""Operon (pyoperon) on a law zoo's training rows: the rival the zoo compares eqln with.

Not a dependency of eqln: `pip install pyoperon` to run it; `eqln-zoo` skips it loudly when
the import fails. Reads rows `inputs..., outputs...` (CSV, no header) and fits one symbolic
regressor per output for --seconds of wall time in all with --seed. The run is cut into
warm-started pieces, first of 1, 1, 2, 4, 8 and 16 generations (checkpoints after 1, 2, 4, ...,
32 generations, which resolve times below a second: Operon's `max_time` counts whole seconds),
then of 1, 1, 2, 4, 8, ... seconds making up --seconds; after each piece the script records the
model's training MSE and its predictions on --far: the zoo reads Operon's time to the law from
them (what Operon would have returned had its budget ended there). The generation pieces come
on top of --seconds (at most a few seconds). Writes JSON
`{"checkpoints": [{"seconds", "training_mse", "far": [[output, ...] per far row]}]}`.
"""

import argparse
import json
import math
import sys
import time

import numpy as np


def pieces(seconds):
    """Whole seconds (Operon's `max_time`) of 1, 1, 2, 4, 8, ...: checkpoints at 1, 2, 4, 8, ...
    seconds, the last piece cut to make up `seconds`."""
    out, left, piece = [], max(1, round(seconds)), 1
    while left > 0:
        out.append(min(piece, left))
        left -= out[-1]
        piece = 1 if len(out) == 1 else 2 * piece
    return out


# Generations per piece before the pieces of whole seconds.
GENERATION_PIECES = (1, 1, 2, 4, 8, 16)


def fit_in_pieces(x, y, xf, seconds, seed, threads):
    """One output: [(elapsed seconds, training MSE, far predictions)] after each piece."""
    from pyoperon.sklearn import SymbolicRegressor

    reg = SymbolicRegressor(
        allowed_symbols="add,sub,mul,div,constant,variable,sin,cos,exp,log,sqrt,square",
        max_time=1,
        generations=1_000_000,
        max_evaluations=1_000_000_000,
        n_threads=threads,
        random_state=seed,
        warm_start=True,
    )
    out, elapsed = [], 0.0
    # The same number of pieces for every output, so that checkpoint i is each output's i-th.
    schedule = [("generations", g) for g in GENERATION_PIECES]
    schedule += [("seconds", s) for s in pieces(seconds)]
    for kind, piece in schedule:
        if kind == "generations":
            reg.generations, reg.max_time = piece, max(1, round(seconds))
        else:
            reg.generations, reg.max_time = 1_000_000, piece
        start = time.perf_counter()
        reg.fit(x, y)
        elapsed += time.perf_counter() - start
        mse = float(np.mean((reg.predict(x) - y) ** 2))
        out.append((elapsed, mse, reg.predict(xf)))
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--train", required=True)
    p.add_argument("--far", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--inputs", type=int, required=True)
    p.add_argument("--outputs", type=int, required=True)
    p.add_argument("--seconds", type=float, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    a = p.parse_args()
    try:
        import pyoperon.sklearn  # noqa: F401
    except ImportError as e:
        print(f"pyoperon is not installed: {e}", file=sys.stderr)
        return 3
    train = np.loadtxt(a.train, delimiter=",", ndmin=2)
    far = np.loadtxt(a.far, delimiter=",", ndmin=2)
    x, y = train[:, : a.inputs], train[:, a.inputs :]
    xf = far[:, : a.inputs]
    per_output = a.seconds / a.outputs
    runs = [
        fit_in_pieces(x, y[:, k], xf, per_output, a.seed, a.threads)
        for k in range(a.outputs)
    ]
    # JSON has no NaN or infinity: a prediction that overflowed is written as null.
    def finite(v):
        return float(v) if math.isfinite(v) else None

    # Checkpoint i: every output after its i-th piece (outputs run one after another, so the
    # time is the sum of theirs).
    checkpoints = []
    for i in range(min(len(r) for r in runs)):
        checkpoints.append(
            {
                "seconds": sum(r[i][0] for r in runs),
                "training_mse": finite(sum(r[i][1] for r in runs) / a.outputs),
                "far": [
                    [finite(v) for v in row]
                    for row in np.column_stack([r[i][2] for r in runs])
                ],
            }
        )
    with open(a.out, "w") as f:
        json.dump({"checkpoints": checkpoints}, f, allow_nan=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
