//! The expanded canonical form for people (the paper's eq. 8): a polynomial in the inputs and
//! in transcendental atoms `f(argument)`, whose arguments are themselves expanded polynomials.
//! Products of sums are multiplied out and like terms collected.

use std::collections::BTreeMap;

use super::{Dag, Func, Node};

/// Most terms an expanded polynomial may have before expansion gives up.
pub const MAX_TERMS: usize = 4096;

/// A factor of a monomial.
#[derive(Clone, Debug, PartialEq)]
pub enum Atom {
    /// Model input `i` (parameters, then time).
    Input(usize),
    /// `f(argument)`.
    Apply(Func, Poly),
}

/// A monomial: `(atom index, power)` pairs, sorted by atom index.
pub type Monomial = Vec<(usize, u32)>;

/// A polynomial over the atoms of an [`Expansion`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Poly {
    /// Coefficient of every monomial (the empty monomial is the constant).
    pub terms: BTreeMap<Monomial, f64>,
}

/// Every output of a model in expanded form, with the atoms they share.
#[derive(Clone, Debug, PartialEq)]
pub struct Expansion {
    /// Atoms; inputs come first, in input order.
    pub atoms: Vec<Atom>,
    /// One polynomial per output.
    pub outputs: Vec<Poly>,
}

/// The expansion would have more than [`MAX_TERMS`] terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge;

impl Poly {
    fn constant(c: f64) -> Poly {
        let mut p = Poly::default();
        if c != 0.0 {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    fn atom(a: usize) -> Poly {
        let mut p = Poly::default();
        p.terms.insert(vec![(a, 1)], 1.0);
        p
    }

    fn add_scaled(&mut self, other: &Poly, c: f64) {
        for (m, v) in &other.terms {
            *self.terms.entry(m.clone()).or_insert(0.0) += c * v;
        }
        self.terms.retain(|_, v| *v != 0.0);
    }

    fn mul(&self, other: &Poly) -> Result<Poly, TooLarge> {
        let mut out = Poly::default();
        for (ma, va) in &self.terms {
            for (mb, vb) in &other.terms {
                *out.terms.entry(merge(ma, mb)).or_insert(0.0) += va * vb;
                if out.terms.len() > MAX_TERMS {
                    return Err(TooLarge);
                }
            }
        }
        out.terms.retain(|_, v| *v != 0.0);
        Ok(out)
    }

    /// Number of additive terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether the polynomial is zero.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The polynomial with its coefficients rounded to `digits` significant digits.
    pub fn rounded(&self, digits: usize) -> Poly {
        let mut p = Poly::default();
        for (m, v) in &self.terms {
            let r = round_significant(*v, digits);
            if r != 0.0 {
                p.terms.insert(m.clone(), r);
            }
        }
        p
    }

    /// Value given the value of every atom it uses.
    pub fn value_at_atoms(&self, atom_values: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(m, c)| {
                m.iter()
                    .fold(*c, |acc, &(a, p)| acc * atom_values[a].powi(p as i32))
            })
            .sum()
    }

    /// Total degree of a monomial in the model inputs, and whether it has a function atom.
    pub fn monomial_kind(m: &Monomial, atoms: &[Atom]) -> (bool, u32) {
        let has_func = m.iter().any(|(a, _)| matches!(atoms[*a], Atom::Apply(..)));
        let degree = m
            .iter()
            .filter(|(a, _)| matches!(atoms[*a], Atom::Input(_)))
            .map(|(_, p)| p)
            .sum();
        (has_func, degree)
    }
}

/// Values of all atoms at `inputs`; an atom's argument only uses earlier atoms.
/// Most term evaluations [`Expansion::rounded_over`] spends choosing the terms to leave out.
pub const ROUNDING_BUDGET: usize = 20_000_000;

fn atom_values(atoms: &[Atom], inputs: &[f64]) -> Vec<f64> {
    let mut values = Vec::with_capacity(atoms.len());
    for a in atoms {
        let v = match a {
            Atom::Input(i) => inputs[*i],
            Atom::Apply(f, arg) => f.eval(arg.value_at_atoms(&values)),
        };
        values.push(v);
    }
    values
}

fn merge(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out: Monomial = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) if x.0 == y.0 => {
                out.push((x.0, x.1 + y.1));
                i += 1;
                j += 1;
            }
            (Some(x), Some(y)) if x.0 < y.0 => {
                out.push(*x);
                i += 1;
            }
            (Some(_), Some(y)) => {
                out.push(*y);
                j += 1;
            }
            (Some(x), None) => {
                out.push(*x);
                i += 1;
            }
            (None, Some(y)) => {
                out.push(*y);
                j += 1;
            }
            (None, None) => break,
        }
    }
    out
}

/// `x` rounded to `digits` significant decimal digits.
pub fn round_significant(x: f64, digits: usize) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{:.*e}", digits.saturating_sub(1), x)
        .parse()
        .unwrap_or(x)
}

/// Expands every root of `dag`.
pub fn expand(dag: &Dag) -> Result<Expansion, TooLarge> {
    let mut atoms: Vec<Atom> = (0..dag.inputs).map(Atom::Input).collect();
    let mut polys: Vec<Poly> = Vec::with_capacity(dag.len());
    for node in dag.nodes() {
        let p = match node {
            Node::Const(c) => Poly::constant(c.0),
            Node::Input(k) => Poly::atom(*k as usize),
            Node::Sum(terms, k) => {
                let mut p = Poly::constant(k.0);
                for (id, c) in terms {
                    p.add_scaled(&polys[id.0 as usize], c.0);
                }
                if p.len() > MAX_TERMS {
                    return Err(TooLarge);
                }
                p
            }
            Node::Product(factors) => {
                let mut p = Poly::constant(1.0);
                for (id, power) in factors {
                    let base = &polys[id.0 as usize];
                    if *power < 0 {
                        return Err(TooLarge);
                    }
                    for _ in 0..*power {
                        p = p.mul(base)?;
                    }
                }
                p
            }
            Node::Apply(f, c) => {
                let a = atoms.len();
                atoms.push(Atom::Apply(*f, polys[c.0 as usize].clone()));
                Poly::atom(a)
            }
        };
        polys.push(p);
    }
    let outputs = dag
        .roots
        .iter()
        .map(|r| polys[r.0 as usize].clone())
        .collect();
    let mut e = Expansion { atoms, outputs };
    e.canonical_phases();
    Ok(e)
}

/// The leading coefficient of a polynomial in print order: the first monomial by falling
/// degree, constant last.
fn leading(p: &Poly, atoms: &[Atom]) -> Option<f64> {
    p.terms
        .iter()
        .filter(|(m, _)| !m.is_empty())
        .min_by(|a, b| {
            let (fa, da) = Poly::monomial_kind(a.0, atoms);
            let (fb, db) = Poly::monomial_kind(b.0, atoms);
            fa.cmp(&fb).then(db.cmp(&da)).then(a.0.cmp(b.0))
        })
        .map(|(_, c)| *c)
}

impl Expansion {
    /// Writes every `sin` and `cos` in one form, so that equal terms print alike whatever
    /// phase training found: the argument's leading coefficient positive (`cos` is even, `sin`
    /// odd) and its constant in `(−π/2, π/2]` (a shift by `kπ` flips the sign for odd `k`); the
    /// sign goes into the coefficients of the terms the atom appears in. Equal up to rounding.
    fn canonical_phases(&mut self) {
        use std::f64::consts::PI;
        for a in 0..self.atoms.len() {
            let Atom::Apply(f @ (Func::Sin | Func::Cos), arg) = &self.atoms[a] else {
                continue;
            };
            let (f, mut arg) = (*f, arg.clone());
            let mut flip = false;
            if leading(&arg, &self.atoms).is_some_and(|c| c < 0.0) {
                for c in arg.terms.values_mut() {
                    *c = -*c;
                }
                flip ^= f == Func::Sin;
            }
            let c = arg.terms.get(&Vec::new()).copied().unwrap_or(0.0);
            let k = (c / PI).round();
            let mut reduced = c - k * PI;
            let mut k = k;
            if reduced <= -PI / 2.0 {
                reduced += PI;
                k -= 1.0;
            }
            if k != 0.0 {
                if reduced == 0.0 {
                    arg.terms.remove(&Vec::new());
                } else {
                    arg.terms.insert(Vec::new(), reduced);
                }
                flip ^= k.rem_euclid(2.0) == 1.0;
            }
            self.atoms[a] = Atom::Apply(f, arg);
            if flip {
                let negate = |p: &mut Poly| {
                    for (m, c) in p.terms.iter_mut() {
                        if m.iter().any(|&(i, pw)| i == a && pw % 2 == 1) {
                            *c = -*c;
                        }
                    }
                };
                self.outputs.iter_mut().for_each(negate);
                for later in &mut self.atoms[a + 1..] {
                    if let Atom::Apply(_, p) = later {
                        negate(p);
                    }
                }
            }
        }
    }

    /// Value of every output at `inputs`.
    pub fn output_values(&self, inputs: &[f64]) -> Vec<f64> {
        let values = atom_values(&self.atoms, inputs);
        self.outputs
            .iter()
            .map(|p| p.value_at_atoms(&values))
            .collect()
    }

    /// The expansion as people read it over a region of the inputs: terms that cannot show
    /// at `digits` significant digits dropped — those whose largest magnitude on a grid of
    /// about 4 096 points over `region` (one interval per input) is below `10^−(digits+3)` of
    /// the largest magnitude of what they are added to (the output, or a function's
    /// argument) — then every constant rounded to `digits` significant digits. Round-off
    /// leftovers of a polished fit (a `1e-14·γ³` beside `1.9·γ·exp(…)`) go; `eqln show`
    /// reports what all of it costs.
    pub fn rounded_over(&self, digits: usize, region: &[crate::domain::Interval]) -> Expansion {
        // Fewer points for large expansions, so that the work stays within a fixed budget of
        // term evaluations (linear in the expansion's size).
        let work: usize = self
            .atoms
            .iter()
            .filter_map(|a| match a {
                Atom::Apply(_, arg) => Some(arg),
                Atom::Input(_) => None,
            })
            .chain(&self.outputs)
            .map(|p| p.terms.keys().map(|m| m.len() + 1).sum::<usize>())
            .sum::<usize>()
            .max(1);
        let budget = (ROUNDING_BUDGET / work).clamp(1, 4096);
        let per = super::interval::pieces_for(region.len(), budget).max(2);
        let points = crate::domain::grid_points(region, per);
        let values: Vec<Vec<f64>> = points.iter().map(|x| atom_values(&self.atoms, x)).collect();
        let keep = 10f64.powi(-(digits as i32 + 3));
        let prune = |p: &Poly| -> Poly {
            let term = |m: &Monomial, c: f64, v: &[f64]| {
                m.iter().fold(c, |acc, &(a, q)| acc * v[a].powi(q as i32))
            };
            // The largest magnitude of each term, in the order of `p.terms`.
            let mut size = vec![0.0f64; p.terms.len()];
            let mut whole = 0.0f64;
            for v in &values {
                let mut sum = 0.0;
                for ((m, c), e) in p.terms.iter().zip(size.iter_mut()) {
                    let t = term(m, *c, v);
                    sum += t;
                    *e = e.max(t.abs());
                }
                whole = whole.max(sum.abs());
            }
            let mut out = Poly::default();
            for ((m, c), &s) in p.terms.iter().zip(&size) {
                // NaN or infinite magnitudes are kept: nothing is known about them.
                if s.is_nan() || whole.is_nan() || s >= keep * whole {
                    out.terms.insert(m.clone(), *c);
                }
            }
            out
        };
        let atoms = self
            .atoms
            .iter()
            .map(|a| match a {
                Atom::Input(i) => Atom::Input(*i),
                Atom::Apply(f, arg) => Atom::Apply(*f, prune(arg)),
            })
            .collect();
        let outputs = self.outputs.iter().map(prune).collect();
        Expansion { atoms, outputs }.rounded(digits)
    }

    /// Every constant rounded to `digits` significant digits.
    pub fn rounded(&self, digits: usize) -> Expansion {
        let atoms: Vec<Atom> = self
            .atoms
            .iter()
            .map(|a| match a {
                Atom::Input(i) => Atom::Input(*i),
                Atom::Apply(f, arg) => Atom::Apply(*f, arg.rounded(digits)),
            })
            .collect();
        let outputs = self.outputs.iter().map(|p| p.rounded(digits)).collect();
        Expansion { atoms, outputs }
    }
}
