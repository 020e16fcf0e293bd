#!/usr/bin/env python3
"""The minimax coefficients of the built-in sin and cos kernels (codegen/src/math/builtin_*).

    python3 scripts/fit_kernels.py            # f64 and f32, about 30 s

For |x| <= pi/4 and z = x^2 the kernels compute

    sin x = x - x z s(z)          s(z) = c0 + c1 z + ... (6 coefficients in f64, 4 in f32)
    cos x = 1 - z/2 + z^2 c(z)    c(z) = c0 + c1 z + ... (6 coefficients in f64, 3 in f32)

Each polynomial minimises the largest relative error over [0, (pi/4)^2] (Remez exchange at 256
bits with mpmath). Rounding all coefficients to the target precision at once would lose part
of that, so they are fixed one at a time: round c0, refit the rest to what is left, and so on.
The script prints the coefficients and the relative error of the rounded polynomial.
"""
import struct

import mpmath as mp

mp.mp.prec = 256


def remez(f, w, a, b, n, iterations=30, grid_size=4000):
    """Coefficients of the degree n-1 polynomial minimising max |w(z) (f(z) - p(z))| on [a, b]."""
    points = [(a + b) / 2 - (b - a) / 2 * mp.cos(mp.pi * i / n) for i in range(n + 1)]
    grid = [(a + b) / 2 - (b - a) / 2 * mp.cos(mp.pi * k / grid_size) for k in range(grid_size + 1)]
    f_grid = [f(z) for z in grid]
    w_grid = [w(z) for z in grid]
    best = None
    for _ in range(iterations):
        # p(z_i) + (-1)^i E / w(z_i) = f(z_i) at the reference points.
        m = mp.matrix(n + 1, n + 1)
        rhs = mp.matrix(n + 1, 1)
        for i, z in enumerate(points):
            for j in range(n):
                m[i, j] = z**j
            m[i, n] = (-1) ** i / w(z)
            rhs[i] = f(z)
        sol = mp.lu_solve(m, rhs)
        coefs = [sol[j] for j in range(n)]
        level = abs(sol[n])
        errors = [w_grid[k] * (f_grid[k] - mp.polyval(coefs[::-1], grid[k])) for k in range(grid_size + 1)]
        worst = max(abs(e) for e in errors)
        if best is None or worst < best[1]:
            best = (coefs, worst)
        if worst <= level * (1 + mp.mpf("1e-6")):
            break
        # The new reference: the largest error of each run of one sign.
        runs, run = [], [0]
        for k in range(1, grid_size + 1):
            if mp.sign(errors[k]) == mp.sign(errors[run[-1]]) or errors[k] == 0:
                run.append(k)
            else:
                runs.append(run)
                run = [k]
        runs.append(run)
        extrema = [max(r, key=lambda k: abs(errors[k])) for r in runs]
        while len(extrema) > n + 1:
            extrema.pop(0 if abs(errors[extrema[0]]) < abs(errors[extrema[-1]]) else -1)
        if len(extrema) < n + 1:
            break
        points = [grid[k] for k in extrema]
    return best[0]


def rounder(bits):
    if bits == 64:
        return float
    return lambda v: struct.unpack("f", struct.pack("f", float(v)))[0]


def fit(f, n, bits):
    """n coefficients of f on [0, (pi/4)^2], rounded one at a time."""
    b = (mp.pi / 4) ** 2
    rnd = rounder(bits)
    fixed = []
    for _ in range(n):
        k = len(fixed)

        def rest(z, fixed=tuple(fixed)):
            return (f(z) - sum(mp.mpf(c) * z**j for j, c in enumerate(fixed))) / z ** len(fixed)

        coefs = remez(rest, lambda z, k=k: z**k / f(z), b * mp.mpf("1e-12") if k else mp.mpf(0), b, n - k)
        fixed.append(rnd(coefs[0]))
    worst = max(
        abs(sum(mp.mpf(c) * z**j for j, c in enumerate(fixed)) / f(z) - 1)
        for z in (b * i / 3000 for i in range(1, 3001))
    )
    return fixed, worst


def s_of(z):
    """(x - sin x) / x^3 as a function of z = x^2."""
    x = mp.sqrt(z)
    return (x - mp.sin(x)) / (z * x) if z > mp.mpf(10) ** -40 else mp.mpf(1) / 6 - z / 120


def c_of(z):
    """(cos x - 1 + z/2) / z^2 as a function of z = x^2."""
    return (mp.cos(mp.sqrt(z)) - 1 + z / 2) / (z * z) if z > mp.mpf(10) ** -40 else mp.mpf(1) / 24 - z / 720


def main():
    for name, f, n, bits in [("sin", s_of, 6, 64), ("cos", c_of, 6, 64), ("sin", s_of, 4, 32), ("cos", c_of, 3, 32)]:
        coefs, worst = fit(f, n, bits)
        text = ", ".join(repr(c) if bits == 64 else "%.9g" % c for c in coefs)
        print(f"f{bits} {name}: relative error 2^{mp.nstr(mp.log(worst, 2), 4)}; coefficients [{text}]")


if __name__ == "__main__":
    main()
