//! Guaranteed enclosures of every output over a box of inputs, by interval arithmetic on the
//! DAG with outward rounding, over a grid of sub-boxes (which keeps the dependency problem of
//! interval arithmetic in check).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::{Dag, Func, Node};
use crate::domain::Interval;

/// Widens an interval outward by a few ulps and a tiny absolute amount, so that the rounding of
/// the f64 operations (and libm's ≤ 1 ulp error) cannot put a true value outside it.
fn widen([lo, hi]: Interval) -> Interval {
    const REL: f64 = 8.0 * f64::EPSILON;
    const ABS: f64 = 1e-300;
    [lo - lo.abs() * REL - ABS, hi + hi.abs() * REL + ABS]
}

/// `c · [lo, hi]`, without rounding.
pub fn scale([lo, hi]: Interval, c: f64) -> Interval {
    if c >= 0.0 {
        [c * lo, c * hi]
    } else {
        [c * hi, c * lo]
    }
}

/// `a · b`, without rounding.
pub fn mul(a: Interval, b: Interval) -> Interval {
    let p = [a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]];
    [
        p.iter().copied().fold(f64::INFINITY, f64::min),
        p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ]
}

fn powi([lo, hi]: Interval, p: i32) -> Interval {
    if p == 1 {
        return [lo, hi];
    }
    if p < 0 {
        if lo <= 0.0 && hi >= 0.0 {
            return [f64::NEG_INFINITY, f64::INFINITY];
        }
        let r = powi([lo, hi], -p);
        return mul([1.0, 1.0], [1.0 / r[1], 1.0 / r[0]]);
    }
    let (a, b) = (lo.powi(p), hi.powi(p));
    if p % 2 == 1 {
        [a, b]
    } else if lo <= 0.0 && hi >= 0.0 {
        [0.0, a.max(b)]
    } else {
        [a.min(b), a.max(b)]
    }
}

/// Whether `[lo, hi]` contains a point `phase + 2πk` for some integer k.
fn contains_periodic(lo: f64, hi: f64, phase: f64) -> bool {
    let k = ((lo - phase) / TAU).ceil();
    phase + k * TAU <= hi
}

fn sin_range([lo, hi]: Interval) -> Interval {
    if !lo.is_finite() || !hi.is_finite() || hi - lo >= TAU {
        return [-1.0, 1.0];
    }
    let (a, b) = (lo.sin(), hi.sin());
    let top = if contains_periodic(lo, hi, FRAC_PI_2) {
        1.0
    } else {
        a.max(b)
    };
    let bottom = if contains_periodic(lo, hi, -FRAC_PI_2) {
        -1.0
    } else {
        a.min(b)
    };
    [bottom, top]
}

fn cos_range([lo, hi]: Interval) -> Interval {
    if !lo.is_finite() || !hi.is_finite() || hi - lo >= TAU {
        return [-1.0, 1.0];
    }
    let (a, b) = (lo.cos(), hi.cos());
    let top = if contains_periodic(lo, hi, 0.0) {
        1.0
    } else {
        a.max(b)
    };
    let bottom = if contains_periodic(lo, hi, PI) {
        -1.0
    } else {
        a.min(b)
    };
    [bottom, top]
}

/// An enclosure of `f(x)` for every `x` in the interval (outward-rounded for f64 and a libm
/// within 1 ulp; callers at another precision widen it further).
pub fn func_range(f: Func, x: Interval) -> Interval {
    let r = match f {
        Func::Sin => sin_range(x),
        Func::Cos => cos_range(x),
        Func::Sigmoid => [crate::units::sigmoid(x[0]), crate::units::sigmoid(x[1])],
        Func::Tanh => [x[0].tanh(), x[1].tanh()],
        Func::Sech => {
            let (a, b) = (crate::units::sech(x[0]), crate::units::sech(x[1]));
            if x[0] <= 0.0 && x[1] >= 0.0 {
                [a.min(b), 1.0]
            } else {
                [a.min(b), a.max(b)]
            }
        }
        // Monotone increasing; e^hi overflows to +∞ for hi > 709.78, which the bound reports.
        Func::Exp => [x[0].exp(), x[1].exp()],
        // Decreasing on (0, ∞); undefined (NaN in code) for arguments ≤ 0, unbounded near 0.
        Func::InvSqrt => {
            if x[0] <= 0.0 {
                [f64::NEG_INFINITY, f64::INFINITY]
            } else {
                [1.0 / x[1].sqrt(), 1.0 / x[0].sqrt()]
            }
        }
        // Decreasing on each side of its pole at 0, which the bound reports as unbounded.
        Func::Recip => {
            if x[0] <= 0.0 && x[1] >= 0.0 {
                [f64::NEG_INFINITY, f64::INFINITY]
            } else {
                [1.0 / x[1], 1.0 / x[0]]
            }
        }
    };
    let [lo, hi] = widen(r);
    match f {
        Func::Sin | Func::Cos | Func::Tanh => [lo.max(-1.0), hi.min(1.0)],
        Func::Sigmoid | Func::Sech => [lo.max(0.0), hi.min(1.0)],
        Func::Exp | Func::InvSqrt => [lo.max(0.0), hi],
        Func::Recip => [lo, hi],
    }
}

impl Dag {
    /// An enclosure of every root over the input box `inputs` (one interval per input).
    pub fn bounds(&self, inputs: &[Interval]) -> Vec<Interval> {
        let v = self.node_bounds(inputs);
        self.roots.iter().map(|r| v[r.0 as usize]).collect()
    }

    /// A node whose enclosure over some sub-box of a grid of `pieces` per dimension is not
    /// finite, with that enclosure: `None` proves every node — every value straight-line code
    /// computes — finite for every input in the box.
    pub fn first_unbounded(&self, inputs: &[Interval], pieces: usize) -> Option<(usize, Interval)> {
        let mut found = None;
        for_each_cell(inputs, pieces, |sub| {
            if found.is_none() {
                found = self
                    .node_bounds(sub)
                    .into_iter()
                    .enumerate()
                    .find(|(_, iv)| !(iv[0].is_finite() && iv[1].is_finite()));
            }
        });
        found
    }

    fn node_bounds(&self, inputs: &[Interval]) -> Vec<Interval> {
        let mut v: Vec<Interval> = Vec::with_capacity(self.len());
        for node in self.nodes() {
            let iv = match node {
                Node::Const(c) => [c.0, c.0],
                Node::Input(i) => inputs[*i as usize],
                Node::Sum(terms, k) => {
                    let mut acc = [k.0, k.0];
                    for (id, c) in terms {
                        let t = scale(v[id.0 as usize], c.0);
                        acc = widen([acc[0] + t[0], acc[1] + t[1]]);
                    }
                    acc
                }
                Node::Product(factors) => {
                    let mut acc = [1.0, 1.0];
                    for (id, p) in factors {
                        acc = widen(mul(acc, widen(powi(v[id.0 as usize], *p))));
                    }
                    acc
                }
                Node::Apply(f, c) => func_range(*f, v[c.0 as usize]),
            };
            // NaN (from inf - inf) means nothing is known.
            let iv = if iv[0].is_nan() || iv[1].is_nan() {
                [f64::NEG_INFINITY, f64::INFINITY]
            } else {
                iv
            };
            v.push(iv);
        }
        v
    }

    /// The union of [`Dag::bounds`] over a grid of `pieces` sub-boxes per input dimension.
    pub fn bounds_subdivided(&self, inputs: &[Interval], pieces: usize) -> Vec<Interval> {
        let mut out = vec![[f64::INFINITY, f64::NEG_INFINITY]; self.roots.len()];
        for_each_cell(inputs, pieces, |sub| {
            for (o, iv) in out.iter_mut().zip(self.bounds(sub)) {
                o[0] = o[0].min(iv[0]);
                o[1] = o[1].max(iv[1]);
            }
        });
        out
    }
}

/// Calls `f` with every sub-box of a grid of `pieces` per dimension over `inputs`.
pub fn for_each_cell(inputs: &[Interval], pieces: usize, mut f: impl FnMut(&[Interval])) {
    let pieces = pieces.max(1);
    let dims = inputs.len();
    let total = pieces.checked_pow(dims as u32).unwrap_or(usize::MAX);
    let mut sub = vec![[0.0, 0.0]; dims];
    for cell in 0..total {
        let mut rest = cell;
        for (d, &[lo, hi]) in inputs.iter().enumerate() {
            let k = rest % pieces;
            rest /= pieces;
            let w = (hi - lo) / pieces as f64;
            let a = if k == 0 { lo } else { lo + w * k as f64 };
            let b = if k + 1 == pieces {
                hi
            } else {
                lo + w * (k + 1) as f64
            };
            sub[d] = [a, b];
        }
        f(&sub);
    }
}

/// Sub-boxes of the guaranteed bounds a user is shown (`eqln show --bounds`, the Python
/// package's `Model.bounds`): enough for tight enclosures in up to four inputs, in milliseconds.
pub const BOUND_CELLS: usize = 4_096;

/// Sub-boxes per dimension so that the grid has at most `budget` cells.
pub fn pieces_for(dims: usize, budget: usize) -> usize {
    let mut k = 1usize;
    while (k + 1)
        .checked_pow(dims as u32)
        .is_some_and(|n| n <= budget)
    {
        k += 1;
    }
    k
}
