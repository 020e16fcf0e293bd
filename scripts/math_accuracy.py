#!/usr/bin/env python3
"""Worst error of the built-in sin, cos and exp in ulp of the exact result (mpmath, 200 bits).

    cargo run --release -p eqln-codegen --example math_samples | python3 scripts/math_accuracy.py

Reads `precision function x y` lines (hexadecimal bits) and prints, per precision and
function, the worst error and how many results are not the correctly rounded one.
"""
import struct
import sys

import mpmath as mp

mp.mp.prec = 200
FORMATS = {"f64": ("<Q", "<d", 52, -1022), "f32": ("<I", "<f", 23, -126)}
FUNCTIONS = {"sin": mp.sin, "cos": mp.cos, "exp": mp.exp}


def value(bits, precision):
    int_format, float_format, _, _ = FORMATS[precision]
    return struct.unpack(float_format, struct.pack(int_format, int(bits, 16)))[0]


def main():
    stats = {}
    for line in sys.stdin:
        precision, name, xb, yb = line.split()
        x, y = value(xb, precision), value(yb, precision)
        exact = FUNCTIONS[name](mp.mpf(x))
        _, _, mantissa, min_exp = FORMATS[precision]
        if exact == 0 or y in (float("inf"), 0.0):
            continue
        exponent = max(int(mp.floor(mp.log(abs(exact), 2))), min_exp)
        error = float(abs(mp.mpf(y) - exact) / mp.mpf(2) ** (exponent - mantissa))
        worst, wrong, count = stats.get((precision, name), (0.0, 0, 0))
        stats[(precision, name)] = (max(worst, error), wrong + (error > 0.5), count + 1)
    for (precision, name), (worst, wrong, count) in sorted(stats.items()):
        print(f"{precision} {name}: worst {worst:.3f} ulp; {wrong} of {count} not correctly rounded")


if __name__ == "__main__":
    main()
