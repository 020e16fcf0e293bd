//! Constants people recognise: short decimals (0.15), simple fractions (1/3), simple multiples
//! of π, √2 and e, simple fractions over π (1/(4π), Coulomb's), sines of whole degrees. A
//! number is recognised only when it equals the constant to round-off ([`SNAP_TOLERANCE`]), so
//! that the equation with the constant is the model's to round-off everywhere, and the
//! generated code can use it too.

use std::f64::consts::{E, PI, SQRT_2};

/// Largest relative distance at which a number is taken for a constant: a few hundred ulps,
/// the round-off of the products and quotients the readable form computes from a network's
/// weights. A fit whose constant is only close (a polished `0.800000000001615`) keeps its
/// digits: the model computes those, inside the box and out.
pub const SNAP_TOLERANCE: f64 = 1e-13;

/// A recognised constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// A decimal of at most four significant digits (printed by its value).
    Decimal,
    /// `p/q`, not a terminating decimal.
    Ratio(i64, i64),
    /// `p·π/q`.
    Pi(i64, i64),
    /// `p/(q·π)`, not a multiple of π.
    OverPi(i64, i64),
    /// `p·√2/q`.
    Sqrt2(i64, i64),
    /// `p·e/q`.
    E(i64, i64),
    /// `±sin(a°)` for a whole number of degrees `a` in 1…89 (printed as `cos((90 − a)°)`
    /// above 45°): the sines and cosines of the angles a skill is specified in.
    Sine(i64, u32),
}

/// Most significant digits of a recognised decimal.
const DECIMAL_DIGITS: usize = 4;
/// Largest denominator of a recognised fraction or multiple of π.
const MAX_DENOMINATOR: i64 = 12;
/// Largest numerator magnitude of a recognised multiple of π, √2 or e.
const MAX_NUMERATOR: i64 = 48;

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a.abs()
    } else {
        gcd(b, a % b)
    }
}

fn close(x: f64, v: f64, tolerance: f64) -> bool {
    (x - v).abs() <= tolerance * v.abs()
}

/// `p/q · base` near `x` with `q ≤ max_q`, in lowest terms, if there is one.
fn multiple(x: f64, base: f64, max_q: i64, tolerance: f64) -> Option<(i64, i64, f64)> {
    for q in 1..=max_q {
        let p = (x * q as f64 / base).round();
        if p == 0.0 || p.abs() > MAX_NUMERATOR as f64 * q as f64 {
            continue;
        }
        let p = p as i64;
        if gcd(p, q) != 1 {
            continue;
        }
        let v = p as f64 * base / q as f64;
        if close(x, v, tolerance) {
            return Some((p, q, v));
        }
    }
    None
}

/// Whether `q` has no prime factors but 2 and 5 (so `p/q` is a terminating decimal).
fn terminates(mut q: i64) -> bool {
    for f in [2, 5] {
        while q % f == 0 {
            q /= f;
        }
    }
    q == 1
}

/// The constant `x` is to round-off ([`SNAP_TOLERANCE`]), with its exact value, if it is one.
pub fn recognise(x: f64) -> Option<(Known, f64)> {
    recognise_within(x, SNAP_TOLERANCE)
}

/// The constant `x` is to a relative `tolerance`, with its exact value, if it is one.
pub fn recognise_within(x: f64, tolerance: f64) -> Option<(Known, f64)> {
    if !x.is_finite() || x == 0.0 {
        return None;
    }
    for d in 1..=DECIMAL_DIGITS {
        let v = eqln_core::expr::poly::round_significant(x, d);
        if close(x, v, tolerance) {
            return Some((Known::Decimal, v));
        }
    }
    if let Some((p, q, v)) = multiple(x, 1.0, MAX_DENOMINATOR, tolerance) {
        if !terminates(q) {
            return Some((Known::Ratio(p, q), v));
        }
    }
    if let Some((p, q, v)) = multiple(x, PI, MAX_DENOMINATOR, tolerance) {
        return Some((Known::Pi(p, q), v));
    }
    if let Some((p, q, _)) = multiple(x, 1.0 / PI, MAX_DENOMINATOR, tolerance) {
        // `multiple` takes p/q·(1/π); printed `p/(q·π)` it must use π's own value.
        let v = p as f64 / (q as f64 * PI);
        if close(x, v, tolerance) {
            return Some((Known::OverPi(p, q), v));
        }
    }
    if let Some((p, q, v)) = multiple(x, SQRT_2, 4, tolerance) {
        return Some((Known::Sqrt2(p, q), v));
    }
    if let Some((p, q, v)) = multiple(x, E, 4, tolerance) {
        return Some((Known::E(p, q), v));
    }
    for a in 1..=89u32 {
        let v = sine_degrees(a);
        if close(x.abs(), v, tolerance) {
            return Some((Known::Sine(x.signum() as i64, a), x.signum() * v));
        }
    }
    None
}

/// `sin(a°)`.
pub fn sine_degrees(a: u32) -> f64 {
    f64::from(a).to_radians().sin()
}

impl Known {
    /// `(numerator, symbol, denominator)`: the constant is `numerator · symbol / denominator`,
    /// or `numerator / (denominator · symbol)` where [`Known::symbol_below`], the symbol `None`
    /// for a plain fraction. `None` for a decimal.
    pub fn parts(self) -> Option<(i64, Option<Symbol>, i64)> {
        match self {
            Known::Decimal => None,
            Known::Ratio(p, q) => Some((p, None, q)),
            Known::Pi(p, q) | Known::OverPi(p, q) => Some((p, Some(Symbol::Pi), q)),
            Known::Sqrt2(p, q) => Some((p, Some(Symbol::Sqrt2), q)),
            Known::E(p, q) => Some((p, Some(Symbol::E), q)),
            Known::Sine(p, a) => Some((p, Some(Symbol::Sine(a)), 1)),
        }
    }
}

impl Known {
    /// Whether the symbol divides (`1/(4π)`) rather than multiplies.
    pub fn symbol_below(self) -> bool {
        matches!(self, Known::OverPi(..))
    }
}

/// A named irrational constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symbol {
    /// π.
    Pi,
    /// √2.
    Sqrt2,
    /// e.
    E,
    /// `sin(a°)`.
    Sine(u32),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_off_neighbours_of_constants_are_recognised() {
        assert_eq!(recognise(0.14999999999999997), Some((Known::Decimal, 0.15)));
        assert_eq!(
            recognise(PI / 2.0 * (1.0 + 1e-15)),
            Some((Known::Pi(1, 2), PI / 2.0))
        );
        assert_eq!(
            recognise(-2.0 * PI * (1.0 + 1e-13)),
            Some((Known::Pi(-2, 1), -2.0 * PI))
        );
        assert_eq!(
            recognise(1.0 / 3.0 + 1e-15),
            Some((Known::Ratio(1, 3), 1.0 / 3.0))
        );
        assert_eq!(
            recognise(SQRT_2 / 2.0),
            Some((Known::Sqrt2(1, 2), SQRT_2 / 2.0))
        );
        assert_eq!(recognise(E), Some((Known::E(1, 1), E)));
        let coulomb = 1.0 / (4.0 * PI);
        assert_eq!(
            recognise(coulomb * (1.0 + 3e-15)),
            Some((Known::OverPi(1, 4), coulomb))
        );
        assert_eq!(
            recognise(-3.0 / (2.0 * PI)),
            Some((Known::OverPi(-3, 2), -3.0 / (2.0 * PI)))
        );
        // A multiple of π is one, not a fraction over π.
        assert_eq!(recognise(PI / 4.0), Some((Known::Pi(1, 4), PI / 4.0)));
        assert_eq!(recognise(0.5000000000000001), Some((Known::Decimal, 0.5)));
        assert_eq!(
            recognise(-0.17364817766693028),
            Some((Known::Sine(-1, 10), -sine_degrees(10)))
        );
        assert_eq!(
            recognise(0.984807753012208),
            Some((Known::Sine(1, 80), sine_degrees(80)))
        );
    }

    #[test]
    fn fitted_numbers_that_only_resemble_a_constant_are_not() {
        // 1e-6 away: a fit that found something near π/2, not π/2.
        assert_eq!(recognise(PI / 2.0 * (1.0 + 1e-6)), None);
        assert_eq!(recognise(0.17364817766693028 + 1e-8), None);
        assert_eq!(recognise(1.8997251447687273), None);
        assert_eq!(recognise(0.15 + 1e-9), None);
        // 0.07958 is 1/(4π) to four digits only.
        assert_eq!(recognise(0.07958), Some((Known::Decimal, 0.07958)));
        assert_eq!(recognise(1.0 / (4.0 * PI) * (1.0 + 1e-9)), None);
        assert_eq!(recognise(0.800000000001615), None);
        assert_eq!(recognise(0.0), None);
        assert_eq!(recognise(f64::NAN), None);
    }
}
