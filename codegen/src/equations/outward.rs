//! Outward-rounded interval arithmetic, shared by the numbers' exact constants ([`super::Num`])
//! and the proofs: the next `f64` below and above a value (`f64::next_down`/`next_up`, stable
//! only after the workspace's minimum Rust version), and `+ − × ÷`, reciprocal and integer
//! powers, each enclosing the exact result.

use eqln_core::domain::Interval;

/// The largest `f64` below `x` (`x` itself when it is infinite or NaN).
pub fn next_down(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    if x == 0.0 {
        return -f64::from_bits(1);
    }
    let bits = x.to_bits();
    f64::from_bits(if x > 0.0 { bits - 1 } else { bits + 1 })
}

/// The smallest `f64` above `x` (`x` itself when it is infinite or NaN).
pub fn next_up(x: f64) -> f64 {
    -next_down(-x)
}

/// One ulp outward on each side: enough for one correctly rounded operation.
pub fn outward([lo, hi]: Interval) -> Interval {
    [next_down(lo), next_up(hi)]
}

fn sane(iv: Interval) -> Interval {
    if iv[0].is_nan() || iv[1].is_nan() {
        [f64::NEG_INFINITY, f64::INFINITY]
    } else {
        iv
    }
}

pub(super) fn add(a: Interval, b: Interval) -> Interval {
    sane(outward([a[0] + b[0], a[1] + b[1]]))
}

pub(super) fn sub(a: Interval, b: Interval) -> Interval {
    sane(outward([a[0] - b[1], a[1] - b[0]]))
}

pub(super) fn mul(a: Interval, b: Interval) -> Interval {
    // 0·∞ is 0 here: a zero factor is exactly zero.
    let m = |x: f64, y: f64| if x == 0.0 || y == 0.0 { 0.0 } else { x * y };
    let p = [m(a[0], b[0]), m(a[0], b[1]), m(a[1], b[0]), m(a[1], b[1])];
    sane(outward([
        p.iter().copied().fold(f64::INFINITY, f64::min),
        p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ]))
}

pub(super) fn recip(a: Interval) -> Interval {
    if a[0] <= 0.0 && a[1] >= 0.0 {
        [f64::NEG_INFINITY, f64::INFINITY]
    } else {
        outward([1.0 / a[1], 1.0 / a[0]])
    }
}

pub(super) fn powi(a: Interval, p: i32) -> Interval {
    if p < 0 {
        return recip(powi(a, -p));
    }
    if p % 2 == 1 {
        // Odd powers are increasing.
        return [powi_point(a[0], p)[0], powi_point(a[1], p)[1]];
    }
    let top = a[0].abs().max(a[1].abs());
    let bottom = if a[0] <= 0.0 && a[1] >= 0.0 {
        0.0
    } else {
        a[0].abs().min(a[1].abs())
    };
    [powi_point(bottom, p)[0].max(0.0), powi_point(top, p)[1]]
}

/// `x^p`, outward-rounded.
fn powi_point(x: f64, p: i32) -> Interval {
    let mut acc = [1.0, 1.0];
    for _ in 0..p {
        acc = mul(acc, [x, x]);
    }
    acc
}

/// `a / b` (everything when `b` holds 0).
pub(super) fn div(a: Interval, b: Interval) -> Interval {
    if b[0] <= 0.0 && b[1] >= 0.0 {
        return [f64::NEG_INFINITY, f64::INFINITY];
    }
    let q = [a[0] / b[0], a[0] / b[1], a[1] / b[0], a[1] / b[1]];
    sane(outward([
        q.iter().copied().fold(f64::INFINITY, f64::min),
        q.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_are_one_ulp_away() {
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(next_up(-1.0), -1.0 + f64::EPSILON / 2.0);
        assert_eq!(next_up(0.0), f64::from_bits(1));
        assert_eq!(next_down(0.0), -f64::from_bits(1));
        assert_eq!(next_up(-f64::from_bits(1)), -0.0);
        assert_eq!(next_up(f64::INFINITY), f64::INFINITY);
        assert_eq!(next_up(f64::MAX), f64::INFINITY);
        assert!(next_down(f64::NAN).is_nan());
    }
}
