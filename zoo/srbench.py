#!/usr/bin/env python3
"""The SRBench check of a law zoo result: is eqln's equation the law, symbolically?

    python3 zoo/srbench.py REQUEST.json

REQUEST.json holds {"program": <eqln show --format sympy of the model, full precision>,
"truth": <the law in SymPy syntax over g1, g2, g3, t, outputs separated by ";">}. Prints a
JSON list with one verdict per output: true when, after every constant of the model is
replaced by the simplest number within 1e-6 (relative, of magnitude at least 1) of it, with
pi and e allowed (`nsimplify`), the difference from the law simplifies to a constant or the
ratio to a non-zero constant (La Cava et al. 2021, SRBench's "symbolic solution"). A model
with more than 400 operations, or one whose simplification takes over 20 s, is not checked
and counts as false.
"""

import json
import signal
import sys

import sympy as sp

MAX_OPS = 400
SECONDS = 20


class TimedOut(Exception):
    pass


def on_alarm(_signum, _frame):
    raise TimedOut()


def snapped(expr):
    """Every float of `expr` replaced by the simplest number within 1e-6 of it."""
    floats = expr.atoms(sp.Float)
    table = {}
    for f in floats:
        tol = 1e-6 * max(1.0, abs(float(f)))
        if abs(float(f)) < tol:
            table[f] = sp.Integer(0)
        else:
            try:
                table[f] = sp.nsimplify(f, [sp.pi, sp.E], tolerance=tol, rational=False)
            except (AssertionError, ValueError, ZeroDivisionError, OverflowError):
                # mpmath's identification gives up on some floats (it asserts a non-zero
                # tolerance); such a constant stays as computed, which can only make the
                # check stricter.
                pass
    return expr.xreplace(table)


def constant(expr):
    return not expr.free_symbols


def symbolic(model, truth):
    if sp.count_ops(model) > MAX_OPS:
        return False
    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(SECONDS)
    try:
        m = snapped(model)
        if constant(sp.simplify(m - truth)):
            return True
        if truth != 0:
            ratio = sp.simplify(m / truth)
            if constant(ratio) and ratio != 0:
                return True
        return False
    except TimedOut:
        return False
    finally:
        signal.alarm(0)


def main() -> int:
    with open(sys.argv[1], encoding="utf-8") as f:
        request = json.load(f)
    env = {}
    exec(request["program"], env)  # eqln's own SymPy output, written by the zoo
    names = {str(s): s for s in env["inputs"]}
    for extra in ("g1", "g2", "g3", "t"):
        names.setdefault(extra, sp.Symbol(extra))
    truths = [sp.sympify(e, locals=names) for e in request["truth"].split(";")]
    models = [sp.sympify(m) for m in env["outputs"]]
    if len(models) != len(truths):
        print(f"{len(models)} outputs, {len(truths)} laws", file=sys.stderr)
        return 2
    print(json.dumps([symbolic(m, t) for m, t in zip(models, truths)]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
