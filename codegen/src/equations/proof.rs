//! Proofs that a printed equation stays within a bound of the network over a box.
//!
//! The printed form and the network are one function up to the numbers: the form, with the
//! exact constants its [`Num`]s enclose, *is* the network (it was built from it by
//! identities). So `network − printed` is the change the form sees when every number moves
//! from its printed value to its exact constant, and that is enclosed node by node, in
//! interval arithmetic over each cell of a grid: a sum's change is the sum of the changes, a
//! product's follows the product rule, `f(x)`'s is `f′(ξ)·Δx` with `ξ` anywhere between the
//! two arguments. The enclosure is first order in the changes, not in the cell, so rounding a
//! constant to three digits is bounded as tightly as it matters, with no cancellation between
//! two separately enclosed functions.
//!
//! The printed numbers are taken as the real numbers their text denotes (the decimal printed,
//! the true π), each within an ulp or two of the value held.

use eqln_core::domain::Interval;
use eqln_core::expr::interval::{for_each_cell, func_range, pieces_for};
use eqln_core::expr::Func;

use super::form::{Form, Num, Readable, SQRT_TAU};
use super::outward::{add, mul, next_up, outward, powi, recip, sub};

/// Grid cells a proof encloses the forms over.
pub const PROOF_CELLS: usize = 4_096;

fn hull(a: Interval, b: Interval) -> Interval {
    [a[0].min(b[0]), a[1].max(b[1])]
}

/// An enclosure of `f′(x)` for every `x` in the interval.
fn derivative_range(f: Func, x: Interval) -> Interval {
    let neg = |[lo, hi]: Interval| [-hi, -lo];
    match f {
        Func::Sin => func_range(Func::Cos, x),
        Func::Cos => neg(func_range(Func::Sin, x)),
        Func::Exp => func_range(Func::Exp, x),
        Func::Sigmoid => {
            let s = func_range(Func::Sigmoid, x);
            mul(s, [1.0 - s[1], 1.0 - s[0]])
        }
        Func::Tanh => {
            let t = powi(func_range(Func::Tanh, x), 2);
            sub([1.0, 1.0], t)
        }
        Func::Sech => neg(mul(func_range(Func::Sech, x), func_range(Func::Tanh, x))),
        Func::InvSqrt => mul(powi(func_range(Func::InvSqrt, x), 3), [-0.5, -0.5]),
        Func::Recip => neg(powi(func_range(Func::Recip, x), 2)),
    }
}

/// A form's printed value and the change to its exact value, enclosed over a cell.
#[derive(Clone, Copy, Debug)]
struct Pair {
    value: Interval,
    change: Interval,
}

/// The real number a printed number denotes, and its change to the exact constant.
fn number(n: &Num) -> Pair {
    let mut value = outward([n.value, n.value]);
    if n.known.is_some() {
        // A constant such as 3π/2 is held to a few ulps.
        for _ in 0..3 {
            value = outward(value);
        }
    }
    if n.value == 0.0 {
        value = [0.0, 0.0];
    }
    Pair {
        value,
        change: sub(n.exact, value),
    }
}

/// `x^p` from `x`: the change is `p·ξ^(p−1)·Δx` for some ξ between the two values.
fn power(x: Pair, p: i32) -> Pair {
    if p == 1 {
        return x;
    }
    let h = hull(x.value, add(x.value, x.change));
    Pair {
        value: powi(x.value, p),
        change: mul(mul([f64::from(p), f64::from(p)], powi(h, p - 1)), x.change),
    }
}

/// `a·b` from `a` and `b`: the change is `a·Δb + Δa·b + Δa·Δb`.
fn product(a: Pair, b: Pair) -> Pair {
    Pair {
        value: mul(a.value, b.value),
        change: add(
            add(mul(a.value, b.change), mul(a.change, b.value)),
            mul(a.change, b.change),
        ),
    }
}

fn enclose(f: &Form, cell: &[Interval], defs: &[Pair]) -> Pair {
    match f {
        Form::Num(n) => number(n),
        Form::Input(i) => Pair {
            value: cell[*i],
            change: [0.0, 0.0],
        },
        Form::Def(k) => defs[*k],
        Form::Sum(ts) => ts.iter().fold(
            Pair {
                value: [0.0, 0.0],
                change: [0.0, 0.0],
            },
            |acc, t| {
                let p = enclose(t, cell, defs);
                Pair {
                    value: add(acc.value, p.value),
                    change: add(acc.change, p.change),
                }
            },
        ),
        Form::Product(fs) => fs.iter().fold(
            Pair {
                value: [1.0, 1.0],
                change: [0.0, 0.0],
            },
            |acc, (x, p)| product(acc, power(enclose(x, cell, defs), *p)),
        ),
        Form::Call(g, a) => {
            let x = enclose(a, cell, defs);
            let h = hull(x.value, add(x.value, x.change));
            Pair {
                value: func_range(*g, x.value),
                change: mul(derivative_range(*g, h), x.change),
            }
        }
        Form::Spread(q, w) => {
            // q²·k with k = 1/(2·w²), printed and exact.
            let q2 = power(enclose(q, cell, defs), 2);
            let w = number(w);
            let printed = recip(mul([2.0, 2.0], powi(w.value, 2)));
            let exact = recip(mul([2.0, 2.0], powi(add(w.value, w.change), 2)));
            let k = Pair {
                value: printed,
                change: sub(exact, printed),
            };
            product(q2, k)
        }
        Form::Normal(w) => {
            let w = number(w);
            let root = [SQRT_TAU, next_up(SQRT_TAU)];
            let printed = recip(mul(w.value, root));
            let exact = recip(mul(add(w.value, w.change), root));
            Pair {
                value: printed,
                change: sub(exact, printed),
            }
        }
    }
}

/// A bound on `|network − printed|` over `region` for every output, given that `r` with its
/// exact constants is the network: the largest change enclosed over a grid of about
/// [`PROOF_CELLS`] cells.
pub fn proven_deviation(r: &Readable, region: &[Interval]) -> Vec<f64> {
    let mut worst = vec![0.0f64; r.outputs.len()];
    let pieces = pieces_for(region.len(), PROOF_CELLS).max(1);
    for_each_cell(region, pieces, |cell| {
        let mut defs = Vec::with_capacity(r.defs.len());
        for d in &r.defs {
            let p = enclose(d, cell, &defs);
            defs.push(p);
        }
        for (w, o) in worst.iter_mut().zip(&r.outputs) {
            let c = enclose(o, cell, &defs).change;
            let e = c[0].abs().max(c[1].abs());
            *w = if e.is_nan() { f64::INFINITY } else { w.max(e) };
        }
    });
    worst
}
