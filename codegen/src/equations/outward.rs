//! Outward rounding for the interval arithmetic of exact constants and proofs: the next `f64`
//! below and above a value (`f64::next_down`/`next_up`, stable only after the workspace's
//! minimum Rust version).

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
