//! The readable form of a model's equations: a small tree per output (and per named
//! definition) in the shape a person writes, whose numbers may be recognised constants and
//! carry an enclosure of the exact constant ([`Num`]), so that what is printed is also what is
//! proven close to the network.

use std::f64::consts::FRAC_PI_2;
use std::ops::{Add, Div, Mul};

use eqln_core::domain::Interval;
use eqln_core::expr::{Dag, Func, Id};

use super::known::Known;
use super::outward::{self as interval, next_up, outward};

/// A number of the readable form: the value printed, and an enclosure of the exact real
/// constant for which the form equals the network identically.
///
/// The form is built from the network by identities (a sum's leading coefficient moved into a
/// product, `e^d` out of an exponential, a phase reduced by quarter turns), each computing new
/// constants in floating point. `exact` carries every such computation in outward-rounded
/// interval arithmetic, so that the true constants are known to lie in it. Printing may then
/// change `value` (recognising a constant, rounding it, leaving a term out by setting it to
/// 0) but never `exact`: the difference between the two is what [`super::proof`] bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num {
    /// The value printed and evaluated (the recognised constant's own value when `known` is
    /// set, 0 for a term left out).
    pub value: f64,
    /// Encloses the exact constant.
    pub exact: Interval,
    /// The recognised constant (`π/2`, `3/20`), which prints instead of the digits.
    pub known: Option<Known>,
}

impl Num {
    /// A number that is exactly `value`.
    pub fn new(value: f64) -> Num {
        Num {
            value,
            exact: [value, value],
            known: None,
        }
    }

    fn from(value: f64, exact: Interval) -> Num {
        // NaN bounds mean nothing is known.
        let exact = if exact[0].is_nan() || exact[1].is_nan() {
            [f64::NEG_INFINITY, f64::INFINITY]
        } else {
            exact
        };
        Num {
            value,
            exact,
            known: None,
        }
    }

    /// Whether the exact constant is 0 (so the term it scales is not there at all).
    pub fn is_zero(&self) -> bool {
        self.exact == [0.0, 0.0]
    }

    /// Whether the number is exactly 1.
    pub fn is_one(&self) -> bool {
        self.value == 1.0 && self.exact == [1.0, 1.0]
    }

    /// `self^p`.
    pub fn powi(self, p: i32) -> Num {
        let mut acc = Num::new(1.0);
        for _ in 0..p.unsigned_abs() {
            acc = acc.mul(self);
        }
        if p < 0 {
            Num::new(1.0).div(acc)
        } else {
            acc
        }
    }

    /// `e^self` (two ulps outward: libm's `exp` is within one).
    pub fn exp(self) -> Num {
        let [lo, hi] = self.exact;
        Num::from(self.value.exp(), outward(outward([lo.exp(), hi.exp()])))
    }

    /// `√self`.
    pub fn sqrt(self) -> Num {
        let [lo, hi] = self.exact;
        Num::from(self.value.sqrt(), outward([lo.max(0.0).sqrt(), hi.sqrt()]))
    }

    /// `self − k·π/2` for a whole number `k`.
    pub fn minus_quarter_turns(self, k: f64) -> Num {
        if k == 0.0 {
            return self;
        }
        // FRAC_PI_2 is just below π/2.
        let half_pi = Num::from(FRAC_PI_2, [FRAC_PI_2, next_up(FRAC_PI_2)]);
        self.add(half_pi.mul(Num::new(-k)))
    }

    /// Whether rounding can shorten the number: it is not a recognised constant, not a term
    /// left out, and has more than one significant digit.
    pub fn is_free(&self) -> bool {
        self.known.is_none()
            && self.value != 0.0
            && eqln_core::expr::poly::round_significant(self.value, 1) != self.value
    }

    /// The number printed as `value` with the same exact constant.
    pub fn printed_as(self, value: f64, known: Option<Known>) -> Num {
        Num {
            value,
            exact: self.exact,
            known,
        }
    }
}

/// A node of the readable form.
#[derive(Clone, Debug, PartialEq)]
pub enum Form {
    /// A number.
    Num(Num),
    /// Model input `i` (parameters, then time).
    Input(usize),
    /// Named definition `k` (`u₁` for k = 0).
    Def(usize),
    /// A sum of terms; a term's sign is that of its leading coefficient.
    Sum(Vec<Form>),
    /// A product of powers; at most one [`Form::Num`] factor, first, with power 1.
    Product(Vec<(Form, i32)>),
    /// `f(argument)`.
    Call(Func, Box<Form>),
    /// `q² / (2·w²)`: the exponent of a Gaussian of width `w`, printed so.
    Spread(Box<Form>, Num),
    /// `1 / (w·√(2π))`: the normal density's factor for a Gaussian of width `w`, a factor of
    /// a product (printed as a division).
    Normal(Num),
}

/// `√(2π)`.
pub const SQRT_TAU: f64 = 2.5066282746310002;

/// The readable form of every output of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Readable {
    /// Named definitions `u₁, u₂, …`; each uses only inputs and earlier definitions.
    pub defs: Vec<Form>,
    /// One form per output.
    pub outputs: Vec<Form>,
}

impl Form {
    /// The constant 1 (an empty product).
    pub fn one() -> Form {
        Form::Product(Vec::new())
    }

    /// The form's coefficient and the rest: `c·rest`, `rest` carrying no number factor.
    pub fn split_coefficient(self) -> (Num, Form) {
        match self {
            Form::Num(n) => (n, Form::one()),
            Form::Product(mut fs) => match fs.first() {
                Some((Form::Num(n), 1)) => {
                    let c = *n;
                    fs.remove(0);
                    (c, Form::product_of(fs))
                }
                _ => (Num::new(1.0), Form::Product(fs)),
            },
            other => (Num::new(1.0), other),
        }
    }

    /// A product from its factors (none a number): the single factor itself when there is
    /// only one with power 1.
    fn product_of(mut fs: Vec<(Form, i32)>) -> Form {
        if fs.len() == 1 && fs[0].1 == 1 {
            fs.remove(0).0
        } else {
            Form::Product(fs)
        }
    }

    /// `c · rest` as it stands, without arithmetic (`rest` carrying no number factor).
    pub fn with_coefficient(c: Num, rest: Form) -> Form {
        if c.is_one() {
            return rest;
        }
        match rest {
            Form::Product(fs) if fs.is_empty() => Form::Num(c),
            Form::Product(mut fs) => {
                fs.insert(0, (Form::Num(c), 1));
                Form::Product(fs)
            }
            other => Form::Product(vec![(Form::Num(c), 1), (other, 1)]),
        }
    }

    /// `c · self`, the number merged into the form's coefficient.
    pub fn times(self, c: Num) -> Form {
        if c.is_one() {
            return self;
        }
        let (k, rest) = self.split_coefficient();
        Form::with_coefficient(c.mul(k), rest)
    }

    /// Whether the form is the number 1.
    pub fn is_one(&self) -> bool {
        matches!(self, Form::Product(fs) if fs.is_empty())
            || matches!(self, Form::Num(n) if n.is_one())
    }

    /// Whether the form prints as 0: a number, or a coefficient, whose value is 0.
    pub fn prints_as_zero(&self) -> bool {
        match self {
            Form::Num(n) => n.value == 0.0,
            Form::Product(fs) => matches!(fs.first(), Some((Form::Num(n), 1)) if n.value == 0.0),
            _ => false,
        }
    }

    /// Value at `inputs`, given the values of the definitions it refers to.
    pub fn eval(&self, inputs: &[f64], defs: &[f64]) -> f64 {
        match self {
            Form::Num(n) => n.value,
            Form::Input(i) => inputs[*i],
            Form::Def(k) => defs[*k],
            Form::Sum(ts) => ts.iter().map(|t| t.eval(inputs, defs)).sum(),
            Form::Product(fs) => fs
                .iter()
                .map(|(f, p)| f.eval(inputs, defs).powi(*p))
                .product(),
            Form::Call(f, a) => f.eval(a.eval(inputs, defs)),
            Form::Spread(q, w) => {
                let q = q.eval(inputs, defs);
                q * q / (2.0 * w.value * w.value)
            }
            Form::Normal(w) => 1.0 / (w.value * SQRT_TAU),
        }
    }

    /// Adds the form, as printed (every number at its printed value), to `dag` through its
    /// normalising constructors, `defs` holding the ids of the definitions.
    pub fn add_to(&self, dag: &mut Dag, defs: &[Id]) -> Id {
        match self {
            Form::Num(n) => dag.constant_node(n.value),
            Form::Input(i) => dag.input(*i),
            Form::Def(k) => defs[*k],
            Form::Sum(ts) => {
                let terms: Vec<(Id, f64)> = ts.iter().map(|t| (t.add_to(dag, defs), 1.0)).collect();
                dag.sum(&terms, 0.0)
            }
            Form::Product(fs) => {
                let factors: Vec<(Id, i32)> =
                    fs.iter().map(|(f, p)| (f.add_to(dag, defs), *p)).collect();
                dag.product(&factors)
            }
            Form::Call(f, a) => {
                let a = a.add_to(dag, defs);
                dag.apply(*f, a)
            }
            Form::Spread(q, w) => {
                let q = q.add_to(dag, defs);
                let q2 = dag.product(&[(q, 2)]);
                dag.sum(&[(q2, 1.0 / (2.0 * w.value * w.value))], 0.0)
            }
            Form::Normal(w) => dag.constant_node(1.0 / (w.value * SQRT_TAU)),
        }
    }

    /// Calls `f` on every number of the form, in print order.
    pub fn for_each_num(&mut self, f: &mut impl FnMut(&mut Num)) {
        match self {
            Form::Num(n) => f(n),
            Form::Input(_) | Form::Def(_) => {}
            Form::Sum(ts) => ts.iter_mut().for_each(|t| t.for_each_num(f)),
            Form::Product(fs) => fs.iter_mut().for_each(|(x, _)| x.for_each_num(f)),
            Form::Call(_, a) => a.for_each_num(f),
            Form::Spread(q, w) => {
                q.for_each_num(f);
                f(w);
            }
            Form::Normal(w) => f(w),
        }
    }

    /// A rough printed length: what choosing between two equal forms minimises.
    pub fn cost(&self) -> usize {
        match self {
            Form::Num(_) => 5,
            Form::Input(_) | Form::Def(_) => 2,
            Form::Sum(ts) => {
                ts.iter().map(Form::cost).sum::<usize>() + 3 * ts.len().saturating_sub(1)
            }
            Form::Product(fs) => fs
                .iter()
                .map(|(f, p)| {
                    let paren = if matches!(f, Form::Sum(_)) { 2 } else { 0 };
                    f.cost() + paren + usize::from(*p != 1) + 1
                })
                .sum::<usize>(),
            Form::Call(_, a) => a.cost() + 5,
            Form::Spread(q, _) => q.cost() + 12,
            Form::Normal(_) => 12,
        }
    }
}

impl Readable {
    /// Value of every definition at `inputs`.
    pub fn def_values(&self, inputs: &[f64]) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.defs.len());
        for d in &self.defs {
            let v = d.eval(inputs, &values);
            values.push(v);
        }
        values
    }

    /// Value of every output at `inputs`.
    pub fn output_values(&self, inputs: &[f64]) -> Vec<f64> {
        let defs = self.def_values(inputs);
        self.outputs.iter().map(|o| o.eval(inputs, &defs)).collect()
    }

    /// The printed equations as a DAG over `inputs` inputs, one root per output, nothing
    /// unused kept.
    pub fn to_dag(&self, inputs: usize) -> Dag {
        let mut dag = Dag::new(inputs);
        let mut ids = Vec::with_capacity(self.defs.len());
        for d in &self.defs {
            let id = d.add_to(&mut dag, &ids);
            ids.push(id);
        }
        dag.roots = self
            .outputs
            .iter()
            .map(|o| o.add_to(&mut dag, &ids))
            .collect();
        dag.compact()
    }

    /// Calls `f` on every number, definitions first, in print order.
    pub fn for_each_num(&mut self, mut f: impl FnMut(&mut Num)) {
        for d in self.defs.iter_mut().chain(self.outputs.iter_mut()) {
            d.for_each_num(&mut f);
        }
    }

    /// Every number rounding can shorten ([`Num::is_free`]) rounded to `digits(k)`
    /// significant digits, `k` counting those numbers in print order.
    pub fn rounded_each(&self, mut digits: impl FnMut(usize) -> usize) -> Readable {
        let mut r = self.clone();
        let mut k = 0;
        r.for_each_num(|n| {
            if n.is_free() {
                n.value = eqln_core::expr::poly::round_significant(n.value, digits(k));
                k += 1;
            }
        });
        r
    }

    /// Every number rounding can shorten rounded to `digits` significant digits.
    pub fn rounded(&self, digits: usize) -> Readable {
        self.rounded_each(|_| digits)
    }

    /// How many numbers rounding can shorten (what [`Readable::rounded_each`] counts).
    pub fn free_numbers(&self) -> usize {
        let mut r = self.clone();
        let mut k = 0;
        r.for_each_num(|n| k += usize::from(n.is_free()));
        k
    }
}

impl std::ops::Mul for Num {
    type Output = Num;

    /// `self · other` (exact when either is exactly 1).
    fn mul(self, other: Num) -> Num {
        if other.is_one() {
            return Num {
                known: None,
                ..self
            };
        }
        if self.is_one() {
            return Num {
                known: None,
                ..other
            };
        }
        Num::from(
            self.value * other.value,
            interval::mul(self.exact, other.exact),
        )
    }
}

impl std::ops::Div for Num {
    type Output = Num;

    /// `self / other`.
    fn div(self, other: Num) -> Num {
        Num::from(
            self.value / other.value,
            interval::div(self.exact, other.exact),
        )
    }
}

impl std::ops::Add for Num {
    type Output = Num;

    /// `self + other`.
    fn add(self, other: Num) -> Num {
        let exact = if self.exact == [0.0, 0.0] {
            other.exact
        } else if other.exact == [0.0, 0.0] {
            self.exact
        } else {
            interval::add(self.exact, other.exact)
        };
        Num::from(self.value + other.value, exact)
    }
}

impl std::ops::Neg for Num {
    type Output = Num;

    /// `−self` (exact).
    fn neg(self) -> Num {
        Num::from(-self.value, [-self.exact[1], -self.exact[0]])
    }
}
