//! The canonical forms the readable form is built from, each an identity (or one to
//! round-off, kept exact in the numbers' enclosures):
//! * a sum that is a factor gives its leading coefficient to the product, so products read
//!   `c·(γ₁ + 0.15)·(1 − cos(…))`;
//! * `exp(−k·q² + d)` becomes `e^d·exp(−q²/(2·w²))`, a Gaussian of width `w = 1/√(2k)`, the
//!   square completed first where the argument has `a·x² + b·x`;
//! * `sin` and `cos` get a positive leading coefficient and a phase reduced by quarter turns
//!   (`sin(x + π/2) = cos x`); `sech` and `tanh` a positive leading coefficient;
//! * terms and factors are ordered the way a person writes them: polynomial terms by falling
//!   degree, parameters before time, the constant, then terms with a function.

use std::f64::consts::{FRAC_PI_2, PI};
use std::ops::{Add, Div, Mul, Neg};

use eqln_core::expr::Func;

use super::form::{Form, Num};
use super::known::{recognise_within, Known, SNAP_TOLERANCE};

/// Largest relative distance at which a phase counts as a short decimal after quarter turns,
/// for choosing how to write a sinusoid (an identity, whatever is chosen): looser than
/// [`SNAP_TOLERANCE`], since nothing is replaced.
const PHASE_TOLERANCE: f64 = 1e-10;

/// How a term sorts: terms with a function last, higher degree first, then by the inputs
/// it uses (parameters before time).
fn term_key(f: &Form) -> (bool, std::cmp::Reverse<i32>, Vec<usize>, Vec<usize>) {
    let rest = f.clone().split_coefficient().1;
    let (mut inputs, mut defs) = (Vec::new(), Vec::new());
    leaves(&rest, &mut inputs, &mut defs);
    inputs.sort_unstable();
    defs.sort_unstable();
    (
        has_function(&rest),
        std::cmp::Reverse(degree(&rest)),
        inputs,
        defs,
    )
}

/// How a factor sorts: functions last, then by the inputs it uses.
fn factor_key(f: &Form) -> (bool, Vec<usize>) {
    let mut inputs = Vec::new();
    leaves(f, &mut inputs, &mut Vec::new());
    inputs.sort_unstable();
    inputs.dedup();
    (has_function(f), inputs)
}

fn has_function(f: &Form) -> bool {
    match f {
        Form::Num(_) | Form::Input(_) | Form::Normal(_) => false,
        Form::Def(_) | Form::Call(..) | Form::Spread(..) => true,
        Form::Sum(ts) => ts.iter().any(has_function),
        Form::Product(fs) => fs.iter().any(|(x, _)| has_function(x)),
    }
}

/// Polynomial degree in the inputs (functions count 0).
fn degree(f: &Form) -> i32 {
    match f {
        Form::Input(_) => 1,
        Form::Sum(ts) => ts.iter().map(degree).max().unwrap_or(0),
        Form::Product(fs) => fs.iter().map(|(x, p)| degree(x) * p).sum(),
        _ => 0,
    }
}

/// The inputs and the definitions `f` uses, with repeats.
fn leaves(f: &Form, inputs: &mut Vec<usize>, defs: &mut Vec<usize>) {
    match f {
        Form::Input(i) => inputs.push(*i),
        Form::Def(k) => defs.push(*k),
        Form::Sum(ts) => ts.iter().for_each(|t| leaves(t, inputs, defs)),
        Form::Product(fs) => fs.iter().for_each(|(x, _)| leaves(x, inputs, defs)),
        Form::Call(_, a) | Form::Spread(a, _) => leaves(a, inputs, defs),
        Form::Num(_) | Form::Normal(_) => {}
    }
}

/// A sum of `terms`: nested sums flattened, like terms combined, zeros dropped, in print order.
pub(super) fn sum(terms: Vec<Form>) -> Form {
    let mut flat: Vec<(Num, Form)> = Vec::with_capacity(terms.len());
    let mut pending = terms;
    while let Some(t) = pending.pop() {
        if let Form::Sum(inner) = t {
            pending.extend(inner);
            continue;
        }
        let (c, rest) = t.split_coefficient();
        match flat.iter_mut().find(|(_, r)| *r == rest) {
            Some((k, _)) => *k = k.add(c),
            None => flat.push((c, rest)),
        }
    }
    flat.retain(|(c, _)| !c.is_zero());
    let mut ts: Vec<Form> = flat
        .into_iter()
        .map(|(c, r)| Form::with_coefficient(c, r))
        .collect();
    ts.sort_by_key(term_key);
    match ts.len() {
        0 => Form::Num(Num::new(0.0)),
        1 => ts.remove(0),
        _ => Form::Sum(ts),
    }
}

/// `s` as `L · s'`, `s'` a sum whose leading term has coefficient 1.
fn normalised(s: Vec<Form>) -> (Num, Form) {
    let lead = s[0].clone().split_coefficient().0;
    let [lo, hi] = lead.exact;
    if lead.value == 0.0 || !lead.value.is_finite() || (lo <= 0.0 && hi >= 0.0) {
        return (Num::new(1.0), Form::Sum(s));
    }
    let terms = s
        .into_iter()
        .enumerate()
        .map(|(k, t)| {
            let (c, rest) = t.split_coefficient();
            // The leading term's coefficient is c/c: exactly 1.
            let c = if k == 0 { Num::new(1.0) } else { c.div(lead) };
            Form::with_coefficient(c, rest)
        })
        .collect();
    (lead, Form::Sum(terms))
}

/// A product of powers: numbers multiplied into one coefficient, nested products flattened,
/// sums normalised ([`normalised`]), equal factors merged, in print order.
pub(super) fn product(factors: Vec<(Form, i32)>) -> Form {
    let mut coef = Num::new(1.0);
    let mut flat: Vec<(Form, i32)> = Vec::with_capacity(factors.len());
    let mut pending = factors;
    while let Some((f, p)) = pending.pop() {
        match f {
            Form::Num(n) => coef = coef.mul(n.powi(p)),
            Form::Product(fs) => pending.extend(fs.into_iter().map(|(g, q)| (g, q * p))),
            Form::Sum(ts) => {
                let (lead, s) = normalised(ts);
                coef = coef.mul(lead.powi(p));
                flat.push((s, p));
            }
            other => flat.push((other, p)),
        }
    }
    let mut merged: Vec<(Form, i32)> = Vec::with_capacity(flat.len());
    for (f, p) in flat {
        match merged.iter_mut().find(|(g, _)| *g == f) {
            Some((_, q)) => *q += p,
            None => merged.push((f, p)),
        }
    }
    merged.retain(|(_, p)| *p != 0);
    merged.sort_by_key(|a| factor_key(&a.0));
    let body = match merged.len() {
        0 => Form::one(),
        1 if merged[0].1 == 1 => merged.remove(0).0,
        _ => Form::Product(merged),
    };
    body.times(coef)
}

/// `f(arg)` in its canonical form (with the coefficient that form brings out).
pub(super) fn call(f: Func, arg: Form) -> Form {
    match f {
        Func::Sin | Func::Cos => periodic(f, arg),
        Func::Exp => exponential(arg),
        // sech is even and tanh odd: a positive leading coefficient, the sign outside.
        Func::Sech | Func::Tanh if leads_negative(&arg) => {
            let sign = if f == Func::Tanh { -1.0 } else { 1.0 };
            let arg = sum(terms_of(arg)
                .into_iter()
                .map(|t| t.times(Num::new(-1.0)))
                .collect());
            Form::Call(f, Box::new(arg)).times(Num::new(sign))
        }
        Func::Recip => reciprocal(arg),
        _ => Form::Call(f, Box::new(arg)),
    }
}

/// `1/(c·x·…/(y·…))` as the quotient it is, `y·…·1/(c·x·…)` (printed `y·…/(c·x·…)`): the
/// reciprocal finalists compute a quotient so. No number changes, so the value is the same.
fn reciprocal(arg: Form) -> Form {
    let keep = |arg: Form| Form::Call(Func::Recip, Box::new(arg));
    let (coef, body) = arg.clone().split_coefficient();
    let factors = match body {
        Form::Product(fs) => fs,
        other => vec![(other, 1)],
    };
    let divides = |(x, p): &(Form, i32)| *p > 0 && matches!(x, Form::Call(Func::Recip, _));
    if coef.value <= 0.0 || !factors.iter().any(divides) {
        return keep(arg);
    }
    let (above, below): (Vec<_>, Vec<_>) = factors.into_iter().partition(|f| divides(f));
    let mut out: Vec<(Form, i32)> = above
        .into_iter()
        .filter_map(|(x, p)| match x {
            Form::Call(_, y) => Some((*y, p)),
            _ => None,
        })
        .collect();
    if !below.is_empty() || coef.value != 1.0 {
        out.push((keep(product(below).times(coef)), 1));
    }
    product(out)
}

/// Whether the first term that is not a number has a negative coefficient.
fn leads_negative(arg: &Form) -> bool {
    let terms = match arg {
        Form::Sum(ts) => ts.as_slice(),
        other => std::slice::from_ref(other),
    };
    terms
        .iter()
        .find(|t| !matches!(t, Form::Num(_)))
        .is_some_and(|t| t.clone().split_coefficient().0.value < 0.0)
}

fn terms_of(f: Form) -> Vec<Form> {
    match f {
        Form::Sum(ts) => ts,
        other => vec![other],
    }
}

/// `sin` or `cos` with a positive leading coefficient and a reduced phase.
fn periodic(mut f: Func, arg: Form) -> Form {
    let mut terms = terms_of(arg);
    let mut phase = Num::new(0.0);
    terms.retain(|t| match t {
        Form::Num(n) => {
            phase = phase.add(*n);
            false
        }
        _ => true,
    });
    let mut sign = Num::new(1.0);
    let minus = Num::new(-1.0);
    if terms
        .first()
        .is_some_and(|t| t.clone().split_coefficient().0.value < 0.0)
    {
        terms = terms.into_iter().map(|t| t.times(minus)).collect();
        phase = phase.neg();
        if f == Func::Sin {
            sign = sign.neg();
        }
    }
    let p = phase.value;
    let mut quarters = (p / FRAC_PI_2).round();
    let exact = (p - quarters * FRAC_PI_2).abs() <= SNAP_TOLERANCE * p.abs().max(1.0);
    if !exact {
        // A phase that is a short decimal after some quarter turns (`0.2292 = 1.8 − π/2`)
        // is written with those turns, so that the decimal shows.
        let decimal = |k: f64| {
            recognise_within(p - k * FRAC_PI_2, PHASE_TOLERANCE)
                .is_some_and(|(known, _)| known == Known::Decimal)
        };
        let nearest = (-3..=3)
            .map(|k| quarters + f64::from(k))
            .filter(|&k| decimal(k))
            .min_by(|a, b| {
                (p - a * FRAC_PI_2)
                    .abs()
                    .total_cmp(&(p - b * FRAC_PI_2).abs())
            });
        match nearest {
            Some(k) => quarters = k,
            // Otherwise whole turns of π only, to a phase in (−π/2, π/2].
            None => {
                quarters = 2.0 * (p / PI).round();
                if p - quarters * FRAC_PI_2 <= -FRAC_PI_2 {
                    quarters -= 2.0;
                }
            }
        }
    }
    // sin(x + kπ/2) and cos(x + kπ/2) for k = 0, 1, 2, 3.
    let (g, s) = match (f, quarters.rem_euclid(4.0) as u8) {
        (Func::Sin, 1) => (Func::Cos, 1.0),
        (Func::Sin, 2) => (Func::Sin, -1.0),
        (Func::Sin, 3) => (Func::Cos, -1.0),
        (Func::Cos, 1) => (Func::Sin, -1.0),
        (Func::Cos, 2) => (Func::Cos, -1.0),
        (Func::Cos, 3) => (Func::Sin, 1.0),
        _ => (f, 1.0),
    };
    f = g;
    sign = sign.mul(Num::new(s));
    let left = phase.minus_quarter_turns(quarters);
    if exact {
        // A quarter turn to round-off: nothing is printed, the exact phase is kept.
        if !left.is_zero() {
            terms.push(Form::Num(left.printed_as(0.0, None)));
        }
    } else if !left.is_zero() {
        terms.push(Form::Num(left));
    }
    Form::Call(f, Box::new(sum(terms))).times(sign)
}

/// `exp(−k·q² + … + d)` as `e^d · exp(−q²/(2·w²) + …)`, the square completed first where the
/// argument has `a·x² + b·x`.
fn exponential(arg: Form) -> Form {
    let mut amplitude = Num::new(1.0);
    let mut raw = Vec::new();
    for t in terms_of(arg) {
        let (c, rest) = t.split_coefficient();
        if rest.is_one() {
            amplitude = amplitude.mul(c.exp());
        } else {
            raw.push(Form::with_coefficient(c, rest));
        }
    }
    let (raw, left) = completed_square(raw);
    let mut terms = Vec::with_capacity(raw.len());
    for t in raw {
        let (c, rest) = t.split_coefficient();
        match rest {
            Form::Product(fs) if c.value < 0.0 && fs.len() == 1 && fs[0].1 == 2 => {
                let q = fs.into_iter().next().map(|x| x.0).unwrap_or_else(Form::one);
                // c·q² = −q²/(2·w²) with w = 1/√(−2c).
                let w = Num::new(1.0).div(c.mul(Num::new(-2.0)).sqrt());
                terms.push(Form::Spread(Box::new(q), w).times(Num::new(-1.0)));
            }
            rest => terms.push(Form::with_coefficient(c, rest)),
        }
    }
    Form::Call(Func::Exp, Box::new(sum(terms))).times(amplitude.mul(left))
}

/// `a·x² + b·x + …` (`a < 0`, one input `x`) as `−(x + b/(2a))²/(2·w²) + …` with
/// `w = 1/√(−2a)`, and the factor `e^(−b²/(4a))` that completing the square leaves.
fn completed_square(mut terms: Vec<Form>) -> (Vec<Form>, Num) {
    let one = Num::new(1.0);
    let square = terms.iter().position(|t| {
        let (c, rest) = t.clone().split_coefficient();
        c.value < 0.0
            && matches!(&rest, Form::Product(fs) if matches!(fs.as_slice(), [(Form::Input(_), 2)]))
    });
    let Some(k) = square else {
        return (terms, one);
    };
    let (a, rest) = terms[k].clone().split_coefficient();
    let Form::Product(fs) = rest else {
        return (terms, one);
    };
    let x = fs[0].0.clone();
    let linear = terms
        .iter()
        .position(|t| t.clone().split_coefficient().1 == x);
    let b = match linear {
        Some(j) => terms[j].clone().split_coefficient().0,
        None => Num::new(0.0),
    };
    // a·x² + b·x = a·(x + b/(2a))² − b²/(4a).
    let two_a = a.mul(Num::new(2.0));
    let shift = b.div(two_a);
    let left = b.mul(b).div(a.mul(Num::new(-4.0)));
    let q = sum(vec![x, Form::Num(shift)]);
    let w = Num::new(1.0).div(a.mul(Num::new(-2.0)).sqrt());
    let spread = Form::Spread(Box::new(q), w).times(Num::new(-1.0));
    let mut drop = vec![k];
    drop.extend(linear);
    drop.sort_unstable();
    for j in drop.into_iter().rev() {
        terms.remove(j);
    }
    terms.push(spread);
    (terms, left.exp())
}
