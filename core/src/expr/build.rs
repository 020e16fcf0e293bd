//! Normalising constructors: every node enters the DAG in canonical form.
//!
//! * sums: zero coefficients vanish, constants fold into the constant term, nested sums
//!   flatten (this merges chains of linear maps through identity units), like terms combine;
//! * products: nested products flatten, constant factors and scaled single terms move out as a
//!   coefficient, equal factors merge into powers (so a square unit is a power 2), and
//!   exponentials merge into one (`e^a · e^b = e^(a + b)`);
//! * functions of constants fold.

use super::{Dag, Func, Id, Node, Value};

impl Dag {
    /// The constant `c`.
    pub fn constant_node(&mut self, c: f64) -> Id {
        self.intern(Node::Const(Value(c)))
    }

    /// Input `i`.
    pub fn input(&mut self, i: usize) -> Id {
        self.intern(Node::Input(i as u32))
    }

    /// `constant + Σ coefficient · term`, normalised.
    pub fn sum(&mut self, terms: &[(Id, f64)], constant: f64) -> Id {
        let mut flat: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
        let mut k = constant;
        for &(id, c) in terms {
            if c == 0.0 {
                continue;
            }
            match self.node(id) {
                Node::Const(v) => k += c * v.0,
                Node::Sum(inner, ik) => {
                    k += c * ik.0;
                    flat.extend(inner.iter().map(|(i, v)| (*i, c * v.0)));
                }
                _ => flat.push((id, c)),
            }
        }
        flat.sort_by_key(|t| t.0);
        let mut merged: Vec<(Id, Value)> = Vec::with_capacity(flat.len());
        for (id, c) in flat {
            match merged.last_mut() {
                Some(last) if last.0 == id => last.1 = Value(last.1 .0 + c),
                _ => merged.push((id, Value(c))),
            }
        }
        merged.retain(|t| t.1 .0 != 0.0);
        match merged.as_slice() {
            [] => self.constant_node(k),
            [(id, c)] if c.0 == 1.0 && k == 0.0 => *id,
            _ => self.intern(Node::Sum(merged, Value(k))),
        }
    }

    /// `Π factor ^ power`, normalised (constant coefficients come out as a one-term sum).
    pub fn product(&mut self, factors: &[(Id, i32)]) -> Id {
        let mut coef = 1.0;
        let mut flat: Vec<(Id, i32)> = Vec::with_capacity(factors.len());
        let mut pending: Vec<(Id, i32)> = factors.to_vec();
        while let Some((id, p)) = pending.pop() {
            if p == 0 {
                continue;
            }
            match self.node(id).clone() {
                Node::Const(v) => coef *= v.0.powi(p),
                Node::Product(inner) => pending.extend(inner.iter().map(|(i, q)| (*i, q * p))),
                Node::Sum(terms, k) if terms.len() == 1 && k.0 == 0.0 => {
                    coef *= terms[0].1 .0.powi(p);
                    pending.push((terms[0].0, p));
                }
                _ => flat.push((id, p)),
            }
        }
        if coef == 0.0 {
            return self.constant_node(0.0);
        }
        // e^a · e^b = e^(a + b), and (e^a)^p = e^(p·a): one call instead of several.
        let exps: Vec<(Id, f64)> = flat
            .iter()
            .filter_map(|&(id, p)| match self.node(id) {
                Node::Apply(Func::Exp, arg) => Some((*arg, f64::from(p))),
                _ => None,
            })
            .collect();
        if exps.len() > 1 || exps.first().is_some_and(|&(_, p)| p != 1.0) {
            flat.retain(|&(id, _)| !matches!(self.node(id), Node::Apply(Func::Exp, _)));
            let arg = self.sum(&exps, 0.0);
            let e = self.apply(Func::Exp, arg);
            match self.constant(e) {
                Some(c) => coef *= c,
                None => flat.push((e, 1)),
            }
        }
        flat.sort_by_key(|f| f.0);
        let mut merged: Vec<(Id, i32)> = Vec::with_capacity(flat.len());
        for (id, p) in flat {
            match merged.last_mut() {
                Some(last) if last.0 == id => last.1 += p,
                _ => merged.push((id, p)),
            }
        }
        merged.retain(|f| f.1 != 0);
        let core = match merged.as_slice() {
            [] => return self.constant_node(coef),
            [(id, 1)] => *id,
            _ => self.intern(Node::Product(merged)),
        };
        if coef == 1.0 {
            core
        } else {
            self.sum(&[(core, coef)], 0.0)
        }
    }

    /// `f(x)`, folded when `x` is constant.
    pub fn apply(&mut self, f: Func, x: Id) -> Id {
        match self.constant(x) {
            Some(c) => self.constant_node(f.eval(c)),
            None => self.intern(Node::Apply(f, x)),
        }
    }
}
