//! What is done to a [`Readable`] form before it is printed: numbers recognised as the
//! constants they are ([`snapped`]), terms too small to show left out ([`without_small_terms`]),
//! and the fewest digits that keep the printed equation within a proven tolerance of the
//! network ([`fewest_digits`]). None of it changes a number's exact constant, so
//! [`proven_deviation`] bounds what each costs.

use eqln_core::domain::{grid_points, Interval};
use eqln_core::expr::interval::pieces_for;
use eqln_core::expr::Dag;
use std::ops::Mul;

use super::form::{Form, Num, Readable};
use super::known::{recognise, recognise_within, Known, SNAP_TOLERANCE};
use super::proof::proven_deviation;

/// A number recognised as a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snap {
    /// The number as computed.
    pub was: f64,
    /// What it is.
    pub known: Known,
    /// The constant's value.
    pub value: f64,
}

/// The form with every number that is a constant to round-off ([`recognise`]) printed as
/// that constant, and the list of what changed.
pub fn snapped(r: &Readable) -> (Readable, Vec<Snap>) {
    snapped_within(r, SNAP_TOLERANCE)
}

/// [`snapped`] with numbers recognised to a relative `tolerance`.
pub fn snapped_within(r: &Readable, tolerance: f64) -> (Readable, Vec<Snap>) {
    let mut out = r.clone();
    let mut snaps = Vec::new();
    out.for_each_num(|n| {
        if n.known.is_some() || n.value == 0.0 {
            return;
        }
        if let Some((known, value)) = recognise_within(n.value, tolerance) {
            if value != n.value || known != Known::Decimal {
                snaps.push(Snap {
                    was: n.value,
                    known,
                    value,
                });
            }
            *n = n.printed_as(value, Some(known));
        }
    });
    out.defs = out.defs.into_iter().map(normal_densities).collect();
    out.outputs = out.outputs.into_iter().map(normal_densities).collect();
    (out, snaps)
}

/// The width of a Gaussian `exp(−q²/(2·w²))` with a recognised width, if `f` is one.
fn gaussian_width(f: &Form) -> Option<Num> {
    let Form::Call(eqln_core::expr::Func::Exp, arg) = f else {
        return None;
    };
    match arg.clone().split_coefficient() {
        (c, Form::Spread(_, w)) if c.value == -1.0 && w.known.is_some() => Some(w),
        _ => None,
    }
}

/// Products `c·exp(−q²/(2·w²))·…` whose `c·w·√(2π)` is a short decimal `d`, written as the
/// normal density they are: `d·exp(−q²/(2·w²))·…/(w·√(2π))`.
fn normal_densities(f: Form) -> Form {
    match f {
        Form::Product(fs) => {
            let fs: Vec<(Form, i32)> = fs
                .into_iter()
                .map(|(x, p)| (normal_densities(x), p))
                .collect();
            let widths: Vec<Num> = fs
                .iter()
                .filter(|(_, p)| *p == 1)
                .filter_map(|(x, _)| gaussian_width(x))
                .collect();
            let (c, rest) = Form::Product(fs.clone()).split_coefficient();
            let [w] = widths.as_slice() else {
                return Form::Product(fs);
            };
            let root = Num {
                value: super::form::SQRT_TAU,
                exact: [
                    super::form::SQRT_TAU,
                    super::outward::next_up(super::form::SQRT_TAU),
                ],
                known: None,
            };
            let d = c.mul(*w).mul(root);
            match recognise(d.value) {
                Some((Known::Decimal, v)) => {
                    let mut factors = match rest {
                        Form::Product(r) => r,
                        other => vec![(other, 1)],
                    };
                    factors.insert(0, (Form::Num(d.printed_as(v, Some(Known::Decimal))), 1));
                    factors.push((Form::Normal(*w), 1));
                    Form::Product(factors)
                }
                _ => Form::Product(fs),
            }
        }
        Form::Sum(ts) => Form::Sum(ts.into_iter().map(normal_densities).collect()),
        Form::Call(g, a) => Form::Call(g, Box::new(normal_densities(*a))),
        Form::Spread(q, w) => Form::Spread(Box::new(normal_densities(*q)), w),
        other => other,
    }
}

/// Sample points over `region`: a grid of about `budget` points.
pub fn sample_points(region: &[Interval], budget: usize) -> Vec<Vec<f64>> {
    grid_points(region, pieces_for(region.len(), budget).max(2))
}

/// The form with the terms of any sum whose largest magnitude over `points` is below `keep`
/// times the largest magnitude of the sum printed as 0 (their exact constants kept): round-off
/// leftovers of a polished fit (a `1e-14·γ³` beside `1.9·γ·exp(…)`), or what cannot show at a
/// given number of digits.
pub fn without_small_terms(r: &Readable, points: &[Vec<f64>], keep: f64) -> Readable {
    let mut out = Readable {
        defs: Vec::with_capacity(r.defs.len()),
        outputs: Vec::new(),
    };
    // Definitions are pruned in order, each evaluated with the pruned ones before it.
    let mut def_values: Vec<Vec<f64>> = vec![Vec::new(); points.len()];
    for d in &r.defs {
        let pruned = prune(d, points, &def_values, keep);
        for (x, dv) in points.iter().zip(&mut def_values) {
            let v = pruned.eval(x, dv);
            dv.push(v);
        }
        out.defs.push(pruned);
    }
    out.outputs = r
        .outputs
        .iter()
        .map(|o| prune(o, points, &def_values, keep))
        .collect();
    out
}

/// A term printed as 0: its coefficient's value 0, its exact constant kept.
fn left_out(t: Form) -> Form {
    let (c, rest) = t.split_coefficient();
    Form::with_coefficient(c.printed_as(0.0, None), rest)
}

fn prune(f: &Form, points: &[Vec<f64>], defs: &[Vec<f64>], keep: f64) -> Form {
    match f {
        Form::Sum(ts) => {
            let ts: Vec<Form> = ts.iter().map(|t| prune(t, points, defs, keep)).collect();
            let mut size = vec![0.0f64; ts.len()];
            let mut whole = 0.0f64;
            for (x, dv) in points.iter().zip(defs) {
                let mut s = 0.0;
                for (t, e) in ts.iter().zip(size.iter_mut()) {
                    let v = t.eval(x, dv);
                    s += v;
                    *e = e.max(v.abs());
                }
                whole = whole.max(s.abs());
            }
            // NaN or infinite magnitudes are kept: nothing is known about them.
            Form::Sum(
                ts.into_iter()
                    .zip(size)
                    .map(|(t, s)| {
                        if s.is_nan() || whole.is_nan() || s >= keep * whole {
                            t
                        } else {
                            left_out(t)
                        }
                    })
                    .collect(),
            )
        }
        Form::Product(fs) => Form::Product(
            fs.iter()
                .map(|(x, p)| (prune(x, points, defs, keep), *p))
                .collect(),
        ),
        Form::Call(g, a) => Form::Call(*g, Box::new(prune(a, points, defs, keep))),
        Form::Spread(q, w) => Form::Spread(Box::new(prune(q, points, defs, keep)), *w),
        other => other.clone(),
    }
}

/// Largest `|printed − network|` over `points`, per output.
pub fn sampled_deviation(r: &Readable, network: &Dag, points: &[Vec<f64>]) -> Vec<f64> {
    let mut worst = vec![0.0f64; network.roots.len()];
    for x in points {
        for ((w, a), b) in worst
            .iter_mut()
            .zip(network.root_values(x))
            .zip(r.output_values(x))
        {
            let d = (a - b).abs();
            *w = if d.is_nan() { f64::INFINITY } else { w.max(d) };
        }
    }
    worst
}

/// Each output's range over `points` (its largest magnitude for a constant output; the
/// smallest positive number for one that is zero everywhere).
pub fn ranges(network: &Dag, points: &[Vec<f64>]) -> Vec<f64> {
    let n = network.roots.len();
    let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
    for x in points {
        for (o, v) in network.root_values(x).into_iter().enumerate() {
            lo[o] = lo[o].min(v);
            hi[o] = hi[o].max(v);
        }
    }
    lo.iter()
        .zip(&hi)
        .map(|(&a, &b)| {
            let range = b - a;
            let t = if range > 0.0 {
                range
            } else {
                a.abs().max(b.abs())
            };
            if t.is_finite() && t > 0.0 {
                t
            } else {
                f64::MIN_POSITIVE
            }
        })
        .collect()
}

/// The printed form rounded with the fewest significant digits per number such that the
/// proven deviation from the network stays within `tolerance[o]` for every output `o`.
/// Numbers are rounded one at a time in print order, the `k`-th of `n` to the fewest digits
/// that keep the proven deviation within `(k + 1)/n` of the tolerance, so that the last
/// number has as much room as the first; then each is shortened further while the whole
/// stays within the tolerance. Returns the form, the digits, and the proven bounds.
pub fn fewest_digits(
    r: &Readable,
    region: &[Interval],
    tolerance: &[f64],
) -> (Readable, Vec<usize>, Vec<f64>) {
    let n = r.free_numbers();
    let mut digits = vec![17usize; n];
    for k in 0..n {
        let share = (k + 1) as f64 / n as f64;
        for d in 1..=17 {
            digits[k] = d;
            let bound = proven_deviation(&r.rounded_each(|j| digits[j]), region);
            if bound.iter().zip(tolerance).all(|(b, t)| *b <= share * t) {
                break;
            }
        }
    }
    // Then each number as short as the whole tolerance allows, the others as they are.
    let within = |digits: &[usize]| {
        proven_deviation(&r.rounded_each(|j| digits[j]), region)
            .iter()
            .zip(tolerance)
            .all(|(b, t)| b <= t)
    };
    for k in 0..n {
        while digits[k] > 1 {
            digits[k] -= 1;
            if !within(&digits) {
                digits[k] += 1;
                break;
            }
        }
    }
    let shown = r.rounded_each(|j| digits[j]);
    let bound = proven_deviation(&shown, region);
    (shown, digits, bound)
}

/// Grid points the printing checks and choices sample.
pub const SAMPLE_POINTS: usize = 4_096;

/// A model's equations as printed: the form, and the constants recognised in it.
#[derive(Clone, Debug)]
pub struct Shown {
    /// What is printed.
    pub form: Readable,
    /// The numbers printed as the constants they are.
    pub snaps: Vec<Snap>,
}

/// The readable form of `network` as printed over `region`:
/// * with `snap`, numbers that are constants to round-off printed as those constants, and
///   round-off leftovers (terms below [`SNAP_TOLERANCE`] of their sum) left out;
/// * with `digits`, terms that cannot show at that many significant digits left out (those
///   below `10^−(digits+3)` of their sum) and every other number rounded.
pub fn shown(network: &Dag, region: &[Interval], digits: Option<usize>, snap: bool) -> Shown {
    let exact = super::readable(network);
    let points = sample_points(region, SAMPLE_POINTS);
    let (mut form, mut snaps) = (exact, Vec::new());
    if snap {
        let (s, list) = snapped(&form);
        form = without_small_terms(&s, &points, SNAP_TOLERANCE);
        snaps = list;
    }
    if let Some(d) = digits {
        let keep = 10f64.powi(-(d as i32 + 3));
        form = without_small_terms(&form, &points, keep).rounded(d);
    }
    Shown { form, snaps }
}
