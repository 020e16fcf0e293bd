#!/usr/bin/env python3
"""Operon (pyoperon) on a law zoo's training rows: the rival the zoo compares eqln with.

Not a dependency of eqln: `pip install pyoperon` to run it; `eqln-zoo` skips it loudly when
the import fails. Reads rows `inputs..., outputs...` (CSV, no header), fits one symbolic
regressor per output for --seconds of wall time with --seed, and writes the first line
`training_mse,<v>` then one row of predictions per row of --far.
"""

import argparse
import sys

import numpy as np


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
        from pyoperon.sklearn import SymbolicRegressor
    except ImportError as e:
        print(f"pyoperon is not installed: {e}", file=sys.stderr)
        return 3
    train = np.loadtxt(a.train, delimiter=",", ndmin=2)
    far = np.loadtxt(a.far, delimiter=",", ndmin=2)
    x, y = train[:, : a.inputs], train[:, a.inputs :]
    xf = far[:, : a.inputs]
    per_output = max(1, int(a.seconds / a.outputs))
    preds, sq = [], 0.0
    for k in range(a.outputs):
        reg = SymbolicRegressor(
            allowed_symbols="add,sub,mul,div,constant,variable,sin,cos,exp,log,sqrt,square",
            max_time=per_output,
            generations=1_000_000,
            max_evaluations=1_000_000_000,
            n_threads=a.threads,
            random_state=a.seed,
        )
        reg.fit(x, y[:, k])
        sq += float(np.mean((reg.predict(x) - y[:, k]) ** 2))
        preds.append(reg.predict(xf))
    with open(a.out, "w") as f:
        f.write(f"training_mse,{sq / a.outputs!r}\n")
        for row in np.column_stack(preds):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
