//! Scaled closed forms: polynomials in a network's inputs and in one transcendental factor at a
//! fitted scale, `sin(a·x)` and `cos(a·x)` or `e^(a·x)`, whose argument `x` is an input or the
//! product of two, and the network that computes such a polynomial exactly.
//!
//! A polynomial cannot state a periodic or exponential motion, and gradient descent reaches
//! one late: on the zoo's dev half `γ·cos(πs)` (`robot-arc`), `γ₁·cos(2πs)` (`robot-circle-3d`),
//! `γ·e^(−4s)` (`robot-approach`) and `γ₁·sin(γ₂·t)` (`feynman-II.11.3-sin`, a frequency that is
//! a task parameter) came from trained brackets or refinement after 32–100 s. With the scale
//! fixed such a law is linear in its coefficients, so the rule here is the polynomial stage's
//! with one more atom: for each argument and factor, the scale whose basis explains the inner
//! demonstrations best (a geometric grid, then golden section) is kept where it leaves at most
//! [`GATE`] of the plain monomials' residual; the factor's best argument then gives the basis
//! ([`scaled_basis`]) that backward elimination and the best small subsets choose from, as for
//! the plain monomials. The scale stays a free parameter of the network, so
//! Levenberg–Marquardt moves it with the coefficients. Nothing here knows the task.

use rayon::prelude::*;

use super::polynomial::{
    explained_sum_of_squares, monomials, polynomial_network, prefixed_network, Polynomial,
};
use crate::data::Samples;
use crate::network::Network;
use crate::units::UnitCounts;

/// The transcendental factor of a scaled basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Factor {
    /// `sin(a·x)` and `cos(a·x)`: any phase, as a sum of the two.
    Periodic,
    /// `e^(a·x)`.
    Exponential,
}

impl Factor {
    /// Both factors, in the order the stage tries them.
    pub const ALL: [Factor; 2] = [Factor::Periodic, Factor::Exponential];

    /// Atoms the factor adds to the inputs: `sin` and `cos`, or `exp`.
    pub fn atoms(self) -> usize {
        match self {
            Factor::Periodic => 2,
            Factor::Exponential => 1,
        }
    }

    /// As in the front's family names.
    pub fn name(self) -> &'static str {
        match self {
            Factor::Periodic => "sin/cos",
            Factor::Exponential => "exp",
        }
    }
}

/// A factor of one input, or of the product of two, at one scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaled {
    /// Which factor.
    pub factor: Factor,
    /// The input it is a function of.
    pub input: usize,
    /// The second input of a product argument, `sin(a·x·x')` (a frequency or rate that is a
    /// task parameter).
    pub times: Option<usize>,
    /// `a` in `sin(a·x)`, `cos(a·x)` or `e^(a·x)`.
    pub scale: f64,
}

/// Highest total degree of a scaled basis, the factor counting 1: `γ₁·s·sin(a·γ₂)` is 3.
pub const SCALED_DEGREE: usize = 3;
/// Degree of the basis the scan of scales fits (fewer columns: it is fitted at every scale).
const SCAN_DEGREE: usize = 2;
/// Most samples the scan fits at each scale (every k-th sample of the inner demonstrations).
const SCAN_SAMPLES: usize = 500;
/// Scales of the scan's geometric grid, per sign.
const SCAN_POINTS: usize = 64;
/// Golden-section steps that refine the best scale of the grid between its neighbours.
const REFINE_STEPS: usize = 40;
/// The range of `a·w` (`w` the input's spread on the inner demonstrations) an exponential
/// factor is scanned over, per sign: `e^(8)` across the data is as steep as least squares in
/// the standardised columns can still weigh against the other monomials.
const EXP_SPAN: [f64; 2] = [0.25, 8.0];
/// Smallest `a·w` of a periodic factor: below it `sin(a·x)` is a polynomial to within noise.
const PERIODIC_LOW: f64 = 0.25;
/// A factor's basis is fitted only where its best scale leaves at most this fraction of the
/// residual that the plain monomials of the scan's degree leave: evidence of the factor in the
/// data, not a flexible column that helps any fit a little.
pub const GATE: f64 = 0.5;

impl Scaled {
    /// The factor's atoms at input `x`, appended to `out`.
    fn push_atoms(&self, x: &[f64], out: &mut Vec<f64>) {
        let z = self.scale * self.argument(x);
        match self.factor {
            Factor::Periodic => out.extend([z.sin(), z.cos()]),
            Factor::Exponential => out.push(z.exp()),
        }
    }

    /// The argument before the scale: the input, or the product of the two.
    fn argument(&self, x: &[f64]) -> f64 {
        x[self.input] * self.times.map_or(1.0, |j| x[j])
    }

    /// As in the front's family names: `sin/cos(a·x2)` or `exp(a·x1·x3)` with the scale.
    pub fn label(&self) -> String {
        let times = self.times.map_or(String::new(), |j| format!("·x{}", j + 1));
        format!(
            "{}({:.4}·x{}{times})",
            self.factor.name(),
            self.scale,
            self.input + 1
        )
    }
}

/// The monomials of exactly degree `d` in `inputs` variables (`d = 0`: the constant).
fn of_degree(inputs: usize, d: usize) -> Vec<Vec<i8>> {
    if d == 0 {
        return vec![vec![0; inputs]];
    }
    monomials(inputs, d)
        .into_iter()
        .filter(|e| {
            e.iter()
                .map(|&k| usize::from(k.unsigned_abs()))
                .sum::<usize>()
                == d
        })
        .collect()
}

/// The basis over the inputs and the factor's atoms (exponents of `inputs + atoms` values), by
/// total degree from 1 to `degree`: the plain monomials of that degree, then each atom times
/// the monomials of one degree less. An atom's exponent is at most 1, and no monomial holds two.
pub fn scaled_basis(inputs: usize, factor: Factor, degree: usize) -> Vec<Vec<i8>> {
    let atoms = factor.atoms();
    let mut out = Vec::new();
    for d in 1..=degree {
        for e in of_degree(inputs, d) {
            let mut full = e;
            full.resize(inputs + atoms, 0);
            out.push(full);
        }
        for j in 0..atoms {
            for e in of_degree(inputs, d - 1) {
                let mut full = e;
                full.resize(inputs + atoms, 0);
                full[inputs + j] = 1;
                out.push(full);
            }
        }
    }
    out
}

/// Every `every`-th sample of `s` with the factor's atoms appended to its inputs.
pub fn extended(s: &Samples, scaled: &Scaled, every: usize) -> Samples {
    let (k, m) = (s.inputs, s.outputs);
    let mut out = Samples::empty(k + scaled.factor.atoms(), m);
    for i in (0..s.len()).step_by(every.max(1)) {
        let x = &s.x[i * k..(i + 1) * k];
        out.x.extend_from_slice(x);
        scaled.push_atoms(x, &mut out.x);
        out.y.extend_from_slice(&s.y[i * m..(i + 1) * m]);
    }
    out
}

/// Every `every`-th sample of `s`.
fn thinned(s: &Samples, every: usize) -> Samples {
    let (k, m) = (s.inputs, s.outputs);
    let mut out = Samples::empty(k, m);
    for i in (0..s.len()).step_by(every.max(1)) {
        out.x.extend_from_slice(&s.x[i * k..(i + 1) * k]);
        out.y.extend_from_slice(&s.y[i * m..(i + 1) * m]);
    }
    out
}

/// The sum of squares of the centred outputs of `s`, over every output.
fn total_sum_of_squares(s: &Samples) -> f64 {
    let (n, m) = (s.len(), s.outputs);
    (0..m)
        .map(|o| {
            let mean = (0..n).map(|i| s.y[i * m + o]).sum::<f64>() / n.max(1) as f64;
            (0..n).map(|i| (s.y[i * m + o] - mean).powi(2)).sum::<f64>()
        })
        .sum()
}

/// The distinct values of `value` over the samples of `s`, sorted, and their spread.
fn distinct(s: &Samples, value: impl Fn(&[f64]) -> f64) -> (Vec<f64>, f64) {
    let mut v: Vec<f64> = s.x.chunks_exact(s.inputs.max(1)).map(value).collect();
    v.sort_by(f64::total_cmp);
    let w = match (v.first(), v.last()) {
        (Some(lo), Some(hi)) if hi > lo => hi - lo,
        _ => 0.0,
    };
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * w);
    (v, w)
}

/// The scales a factor of `at`'s argument is scanned over, as ranges (a geometric grid in
/// each), or none: an argument constant on the samples, or a periodic factor whose inputs
/// have too few distinct values to show a period. The range is of `a·w`, `w` the argument's
/// spread; a periodic factor's highest keeps two samples per half period along its input
/// with the most distinct values.
fn scan_ranges(s: &Samples, factor: Factor, at: &Scaled) -> Vec<[f64; 2]> {
    let (_, w) = distinct(s, |x| at.argument(x));
    if w <= 0.0 {
        return Vec::new();
    }
    let levels = |i: usize| distinct(s, |x| x[i]).0.len();
    let steps = levels(at.input).max(at.times.map_or(0, levels));
    let per = |span: [f64; 2]| [span[0] / w, span[1] / w];
    match factor {
        Factor::Periodic => {
            let high = std::f64::consts::PI * (steps as f64 - 1.0) / 2.0;
            if high <= PERIODIC_LOW {
                Vec::new()
            } else {
                vec![per([PERIODIC_LOW, high])]
            }
        }
        Factor::Exponential => vec![per(EXP_SPAN), per([-EXP_SPAN[1], -EXP_SPAN[0]])],
    }
}

/// The scale of `factor` on the argument of `argument` whose scan basis explains `s` best,
/// with what it explains (−∞ where the factor overflows): the grid's best, refined by golden
/// section between its neighbours.
fn best_scale(s: &Samples, argument: Scaled, basis: &[Vec<i8>]) -> Option<(f64, Scaled)> {
    let at = |scale: f64| Scaled { scale, ..argument };
    // A scale whose factor overflows on the samples (an exponential of an input far from 0)
    // explains nothing.
    let explained = |scale: f64| {
        let e = explained_sum_of_squares(basis, &extended(s, &at(scale), 1));
        if e.is_finite() {
            e
        } else {
            f64::NEG_INFINITY
        }
    };
    let mut best: Option<(f64, f64, f64, f64)> = None; // (explained, scale, low, high)
    for [lo, hi] in scan_ranges(s, argument.factor, &argument) {
        let (l0, l1) = (lo.abs().ln(), hi.abs().ln());
        let sign = lo.signum();
        let grid: Vec<f64> = (0..SCAN_POINTS)
            .map(|i| sign * (l0 + (l1 - l0) * i as f64 / (SCAN_POINTS - 1) as f64).exp())
            .collect();
        let scores: Vec<f64> = grid.iter().map(|&a| explained(a)).collect();
        let Some(i) = (0..grid.len()).max_by(|&a, &b| scores[a].total_cmp(&scores[b])) else {
            continue;
        };
        if best.is_none_or(|b| scores[i] > b.0) {
            let low = grid[i.saturating_sub(1)];
            let high = grid[(i + 1).min(grid.len() - 1)];
            best = Some((scores[i], grid[i], low, high));
        }
    }
    let (mut top, mut scale, mut a, mut b) = best?;
    // Golden section on the bracket around the grid's best (explained is smooth in the scale).
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (explained(c), explained(d));
    for _ in 0..REFINE_STEPS {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - ratio * (b - a);
            fc = explained(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + ratio * (b - a);
            fd = explained(d);
        }
    }
    for (f, x) in [(fc, c), (fd, d)] {
        if f > top {
            (top, scale) = (f, x);
        }
    }
    Some((top, at(scale)))
}

/// The factors worth a scaled basis on the inner demonstrations `s`: for each factor, its best
/// argument (an input, or the product of two) and scale, kept where it leaves at most
/// [`GATE`] of the residual of the plain monomials of the scan's degree (and where those do
/// not already fit to round-off).
///
/// `heartbeat` is called after each argument's scan (a caller's cancellation point).
pub fn best_scales(s: &Samples, heartbeat: &(dyn Fn() + Sync)) -> Vec<Scaled> {
    let every = s.len().div_ceil(SCAN_SAMPLES);
    let s = thinned(s, every);
    let total = total_sum_of_squares(&s);
    let plain = monomials(s.inputs, SCAN_DEGREE);
    let plain_residual = total - explained_sum_of_squares(&plain, &s);
    // A residual that is NaN (an overflowed sample) or at round-off leaves nothing to find.
    if plain_residual.is_nan() || plain_residual <= 1e-20 * total {
        return Vec::new();
    }
    let mut out = Vec::new();
    for factor in Factor::ALL {
        let basis = scaled_basis(s.inputs, factor, SCAN_DEGREE);
        let k = s.inputs;
        let arguments = (0..k).flat_map(|i| {
            std::iter::once(None)
                .chain((i + 1..k).map(Some))
                .map(move |times| Scaled {
                    factor,
                    input: i,
                    times,
                    scale: 1.0,
                })
        });
        let arguments: Vec<Scaled> = arguments.collect();
        let scanned: Vec<(f64, Scaled)> = arguments
            .par_iter()
            .filter_map(|&argument| {
                let found = best_scale(&s, argument, &basis);
                heartbeat();
                found
            })
            .map(|(explained, c)| (total - explained, c))
            .collect();
        let best = scanned.into_iter().min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((r, c)) = best {
            if r.is_finite() && r <= GATE * plain_residual {
                out.push(c);
            }
        }
    }
    out
}

/// Whether a polynomial over the extended inputs uses the factor at all.
pub fn uses_factor(inputs: usize, poly: &Polynomial) -> bool {
    poly.terms
        .iter()
        .any(|e| e[inputs..].iter().any(|&k| k != 0))
}

/// A network of `inputs` inputs that computes `poly`, a polynomial over the inputs and the
/// atoms of `scaled`: a layer of identity units (the inputs some monomial uses) and the
/// factor's `sin` and `cos` or `exp` units (weight `a` on the argument, no bias), then the
/// network of [`polynomial_network`] over those values. A product argument comes from a layer
/// before, of the same identity units and one product unit. `None` without terms.
pub fn scaled_network(inputs: usize, scaled: &Scaled, poly: &Polynomial) -> Option<Network> {
    let plain: Vec<usize> = (0..inputs)
        .filter(|&i| poly.terms.iter().any(|e| e[i] > 0))
        .collect();
    let atoms: Vec<usize> = (0..scaled.factor.atoms())
        .filter(|&j| poly.terms.iter().any(|e| e[inputs + j] > 0))
        .collect();
    let terms = poly
        .terms
        .iter()
        .map(|e| {
            plain
                .iter()
                .map(|&i| e[i])
                .chain(atoms.iter().map(|&j| e[inputs + j]))
                .collect()
        })
        .collect();
    let inner = polynomial_network(
        plain.len() + atoms.len(),
        &Polynomial {
            terms,
            ..poly.clone()
        },
    )?;
    let mut factor = UnitCounts {
        id: plain.len(),
        ..UnitCounts::default()
    };
    match scaled.factor {
        // The canonical order of a layer puts sin before cos, as the atoms are.
        Factor::Periodic => {
            factor.sin = usize::from(atoms.contains(&0));
            factor.cos = usize::from(atoms.contains(&1));
        }
        Factor::Exponential => factor.exp = atoms.len(),
    }
    let product = UnitCounts {
        id: plain.len(),
        mul: 1,
        ..UnitCounts::default()
    };
    let prefix = if scaled.times.is_some() {
        vec![product, factor]
    } else {
        vec![factor]
    };
    let mut net = prefixed_network(inputs, &prefix, &inner);
    let shapes = net.shapes().to_vec();
    let p = net.params_mut();
    let at = |l: usize, r: usize, col: usize| shapes[l].weights + r * shapes[l].cols + col;
    // The argument's place in the factor layer's input: the input itself, or the product.
    let argument = match scaled.times {
        Some(j) => {
            for (r, &i) in plain.iter().enumerate() {
                p[at(0, r, i)] = 1.0;
            }
            p[at(0, plain.len(), scaled.input)] = 1.0;
            p[at(0, plain.len() + 1, j)] = 1.0;
            plain.len()
        }
        None => scaled.input,
    };
    let l = prefix.len() - 1;
    for r in 0..plain.len() {
        // After a product layer the identity units carry the plain inputs in their order.
        let col = if scaled.times.is_some() { r } else { plain[r] };
        p[at(l, r, col)] = 1.0;
    }
    for r in plain.len()..plain.len() + atoms.len() {
        p[at(l, r, argument)] = scaled.scale;
    }
    Some(net)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of `law` over γ in [0.2, 1] (5 levels) and 40 time steps in [0, 1].
    fn samples(law: &dyn Fn(f64, f64) -> f64) -> Samples {
        let mut s = Samples::empty(2, 1);
        for i in 0..5 {
            for j in 0..40 {
                let g = 0.2 + 0.8 * f64::from(i) / 4.0;
                let t = f64::from(j) / 39.0;
                s.x.extend([g, t]);
                s.y.push(law(g, t));
            }
        }
        s
    }

    fn best_scales_of(s: &Samples) -> Vec<Scaled> {
        best_scales(s, &|| ())
    }

    #[test]
    fn the_scaled_basis_holds_each_atom_once_by_total_degree() {
        let basis = scaled_basis(2, Factor::Periodic, 3);
        // Plain: 2 + 3 + 4; each of the two atoms times 1 + 2 + 3 monomials.
        assert_eq!(basis.len(), 9 + 2 * 6);
        assert!(basis
            .iter()
            .all(|e| e[2] + e[3] <= 1 && e.iter().all(|&k| k >= 0)));
        let degree = |e: &Vec<i8>| e.iter().map(|&k| k as usize).sum::<usize>();
        assert!(basis.windows(2).all(|w| degree(&w[0]) <= degree(&w[1])));
        assert!(basis.contains(&vec![1, 1, 0, 1]) && basis.contains(&vec![0, 0, 1, 0]));
        assert_eq!(scaled_basis(2, Factor::Exponential, 2).len(), 2 + 3 + 1 + 2);
    }

    #[test]
    fn the_scan_finds_the_period_and_the_rate_and_nothing_in_a_polynomial() {
        let pi = std::f64::consts::PI;
        let found = best_scales_of(&samples(&|g, t| g * (pi * t).cos()));
        let periodic = found.iter().find(|c| c.factor == Factor::Periodic).unwrap();
        assert_eq!(periodic.input, 1);
        // To the normal equations' precision; polishing takes the scale the rest of the way.
        assert!((periodic.scale - pi).abs() < 1e-4, "{periodic:?}");
        let found = best_scales_of(&samples(&|g, t| g * (-4.0 * t).exp()));
        let exp = found
            .iter()
            .find(|c| c.factor == Factor::Exponential)
            .unwrap();
        assert!(
            (exp.input, (exp.scale + 4.0).abs() < 1e-4) == (1, true),
            "{exp:?}"
        );
        // A polynomial the scan's monomials fit to round-off needs no factor.
        assert!(best_scales_of(&samples(&|g, t| 2.0 * g * t - t * t)).is_empty());
    }

    #[test]
    fn a_scaled_network_computes_its_polynomial() {
        let scaled = Scaled {
            factor: Factor::Periodic,
            input: 1,
            times: None,
            scale: 2.5,
        };
        // 0.5 + 2γ·sin(2.5t) − 3γt·cos(2.5t) + 0.25t²
        let poly = Polynomial {
            terms: vec![vec![1, 0, 1, 0], vec![1, 1, 0, 1], vec![0, 2, 0, 0]],
            coefficients: vec![vec![2.0, -3.0, 0.25]],
            intercepts: vec![0.5],
        };
        assert!(uses_factor(2, &poly));
        let net = scaled_network(2, &scaled, &poly).unwrap();
        let first = net.architecture().hidden[0];
        assert_eq!((first.id, first.sin, first.cos), (2, 1, 1));
        for [g, t] in [[0.3f64, 0.9f64], [1.5, -0.2], [2.1, 3.0]] {
            let want =
                0.5 + 2.0 * g * (2.5 * t).sin() - 3.0 * g * t * (2.5 * t).cos() + 0.25 * t * t;
            let got = net.forward(&[g, t])[0];
            assert!((want - got).abs() < 1e-12, "{g}, {t}: {want} against {got}");
        }
        let exp = Scaled {
            factor: Factor::Exponential,
            input: 0,
            times: None,
            scale: -1.5,
        };
        let poly = Polynomial {
            terms: vec![vec![0, 1, 1]],
            coefficients: vec![vec![4.0]],
            intercepts: vec![-1.0],
        };
        let net = scaled_network(2, &exp, &poly).unwrap();
        let got = net.forward(&[0.7, 1.3])[0];
        assert!(
            (got - (4.0 * 1.3 * (-1.05f64).exp() - 1.0)).abs() < 1e-12,
            "{got}"
        );
        // A product argument: 3γ·cos(2γt) + t, the product one layer before the factor.
        let product = Scaled {
            factor: Factor::Periodic,
            input: 0,
            times: Some(1),
            scale: 2.0,
        };
        let poly = Polynomial {
            terms: vec![vec![1, 0, 0, 1], vec![0, 1, 0, 0]],
            coefficients: vec![vec![3.0, 1.0]],
            intercepts: vec![0.0],
        };
        let net = scaled_network(2, &product, &poly).unwrap();
        assert_eq!(net.architecture().hidden[0].mul, 1);
        for [g, t] in [[0.3f64, 0.9f64], [1.5, -0.2], [2.1, 3.0]] {
            let want = 3.0 * g * (2.0 * g * t).cos() + t;
            let got = net.forward(&[g, t])[0];
            assert!((want - got).abs() < 1e-12, "{g}, {t}: {want} against {got}");
        }
    }

    #[test]
    fn an_exponential_that_overflows_on_the_samples_is_never_the_best_scale() {
        // Time as absolute seconds, 400 to 401: e^(a·t) overflows at most of the scan's scales.
        let mut s = samples(&|g, t| g * (3.0 * t).sin());
        for x in s.x.chunks_exact_mut(2) {
            x[1] += 400.0;
        }
        for c in best_scales_of(&s) {
            assert!(c.scale.is_finite(), "{c:?}");
            let e = extended(&s, &c, 1);
            assert!(e.x.iter().all(|v| v.is_finite()), "{c:?}");
        }
    }

    #[test]
    fn the_scan_finds_a_frequency_that_is_a_task_parameter() {
        let found = best_scales_of(&samples(&|g, t| 0.5 * (3.0 * g * t).sin()));
        let periodic = found.iter().find(|c| c.factor == Factor::Periodic).unwrap();
        assert_eq!(
            (periodic.input, periodic.times),
            (0, Some(1)),
            "{periodic:?}"
        );
        assert!((periodic.scale - 3.0).abs() < 1e-4, "{periodic:?}");
    }
}
