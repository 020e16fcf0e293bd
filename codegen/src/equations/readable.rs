//! From a model's DAG to its [`Readable`] form: each node printed in the shorter of its own
//! structure (the network's factored shape, which a product of sums keeps) and its expansion
//! (with common factors pulled out), and a node several others share printed once, as a named
//! definition, so that the printed size follows the DAG rather than its expansion.
//!
//! The rewrites on the way, each an identity, are [`super::canonical`]'s.

use std::collections::BTreeMap;
use std::ops::{Add, Mul};

use eqln_core::expr::{Dag, Node};

use super::canonical::{call, product, sum};
use super::form::{Form, Num, Readable};

/// A shared node becomes a named definition when printing it at every use would repeat at
/// least this much (a little more than a Gaussian): less reads better inline.
const DEFINITION_COST: usize = 40;
/// Most terms of an expansion considered as a node's printed form.
const MAX_EXPANDED_TERMS: usize = 32;

/// A polynomial over DAG nodes taken as atoms (inputs, functions, definitions).
type Poly = BTreeMap<Vec<(u32, i32)>, Num>;

/// The readable form of every root of `dag`, every number as computed (not recognised: see
/// [`super::snapped`]).
pub fn readable(dag: &Dag) -> Readable {
    let mut uses = vec![0u32; dag.len()];
    for r in &dag.roots {
        uses[r.0 as usize] += 1;
    }
    for node in dag.nodes() {
        for c in node.children() {
            uses[c.0 as usize] += 1;
        }
    }
    let mut forms: Vec<Form> = Vec::with_capacity(dag.len());
    let mut polys: Vec<Option<Poly>> = Vec::with_capacity(dag.len());
    let mut defs = Vec::new();
    for (i, node) in dag.nodes().iter().enumerate() {
        let structural = structural(node, &forms);
        let poly = node_poly(i as u32, node, &polys);
        let form = match poly.as_ref().filter(|p| p.len() <= MAX_EXPANDED_TERMS) {
            Some(p) if matches!(node, Node::Sum(..) | Node::Product(_)) => {
                let expanded = expanded(p, &forms);
                // A sum whose polynomial terms expand into like terms is one polynomial the
                // network happened to split: it reads best as that polynomial (beside plain
                // function terms), if not much longer.
                let input = |a: u32| matches!(dag.nodes()[a as usize], Node::Input(_));
                let polynomial = p
                    .keys()
                    .all(|m| m.iter().all(|&(a, _)| input(a)) || matches!(m.as_slice(), [(_, 1)]));
                let merges = match node {
                    Node::Sum(terms, k) if polynomial => {
                        let parts: usize = terms
                            .iter()
                            .map(|(id, _)| polys[id.0 as usize].as_ref().map_or(0, Poly::len))
                            .sum::<usize>()
                            + usize::from(k.0 != 0.0);
                        p.len() < parts
                    }
                    _ => false,
                };
                let (e, st) = (expanded.cost(), structural.cost());
                if e < st || (merges && 2 * e <= 3 * st) {
                    expanded
                } else {
                    structural
                }
            }
            _ => structural,
        };
        let shared = uses[i] >= 2 && !matches!(node, Node::Const(_) | Node::Input(_));
        if shared && form.cost() * (uses[i] as usize - 1) >= DEFINITION_COST {
            // The definition without its coefficient, which stays where it is used.
            let (c, rest) = form.split_coefficient();
            defs.push(rest);
            forms.push(Form::Def(defs.len() - 1).times(c));
            polys.push(Some(atom(i as u32)));
        } else {
            forms.push(form);
            polys.push(poly);
        }
    }
    Readable {
        defs,
        outputs: dag
            .roots
            .iter()
            .map(|r| forms[r.0 as usize].clone())
            .collect(),
    }
}

fn atom(i: u32) -> Poly {
    Poly::from([(vec![(i, 1)], Num::new(1.0))])
}

/// The node's expansion over atoms, `None` when it is too large or has a negative power.
fn node_poly(i: u32, node: &Node, polys: &[Option<Poly>]) -> Option<Poly> {
    match node {
        Node::Const(c) => Some(Poly::from([(Vec::new(), Num::new(c.0))])),
        Node::Input(_) | Node::Apply(..) => Some(atom(i)),
        Node::Sum(terms, k) => {
            let mut p = Poly::new();
            if k.0 != 0.0 {
                p.insert(Vec::new(), Num::new(k.0));
            }
            for (id, c) in terms {
                for (m, v) in polys[id.0 as usize].as_ref()? {
                    let e = p.entry(m.clone()).or_insert(Num::new(0.0));
                    *e = e.add(Num::new(c.0).mul(*v));
                }
            }
            p.retain(|_, v| !v.is_zero());
            (p.len() <= 4 * MAX_EXPANDED_TERMS).then_some(p)
        }
        Node::Product(factors) => {
            let mut p = Poly::from([(Vec::new(), Num::new(1.0))]);
            for (id, power) in factors {
                if *power < 0 {
                    return None;
                }
                let base = polys[id.0 as usize].as_ref()?;
                for _ in 0..*power {
                    p = multiply(&p, base)?;
                }
            }
            Some(p)
        }
    }
}

fn multiply(a: &Poly, b: &Poly) -> Option<Poly> {
    let mut out = Poly::new();
    for (ma, va) in a {
        for (mb, vb) in b {
            let mut m: BTreeMap<u32, i32> = ma.iter().copied().collect();
            for &(x, p) in mb {
                *m.entry(x).or_insert(0) += p;
            }
            let e = out.entry(m.into_iter().collect()).or_insert(Num::new(0.0));
            *e = e.add(va.mul(*vb));
            if out.len() > 4 * MAX_EXPANDED_TERMS {
                return None;
            }
        }
    }
    out.retain(|_, v| !v.is_zero());
    Some(out)
}

/// The node in its own shape, from the forms of its children.
fn structural(node: &Node, forms: &[Form]) -> Form {
    match node {
        Node::Const(c) => Form::Num(Num::new(c.0)),
        Node::Input(i) => Form::Input(*i as usize),
        Node::Sum(terms, k) => {
            let mut ts: Vec<Form> = terms
                .iter()
                .map(|(id, c)| forms[id.0 as usize].clone().times(Num::new(c.0)))
                .collect();
            if k.0 != 0.0 {
                ts.push(Form::Num(Num::new(k.0)));
            }
            sum(ts)
        }
        Node::Product(factors) => product(
            factors
                .iter()
                .map(|(id, p)| (forms[id.0 as usize].clone(), *p))
                .collect(),
        ),
        Node::Apply(f, c) => call(*f, forms[c.0 as usize].clone()),
    }
}

/// The expansion `p` as a sum, or as a common factor times a sum when every term shares one.
fn expanded(p: &Poly, forms: &[Form]) -> Form {
    let monomial = |m: &[(u32, i32)], c: Num| {
        product(
            m.iter()
                .map(|&(a, q)| (forms[a as usize].clone(), q))
                .collect(),
        )
        .times(c)
    };
    let flat = sum(p.iter().map(|(m, c)| monomial(m, *c)).collect());
    // The atoms every term has, each at its lowest power.
    let mut common: Vec<(u32, i32)> = p.keys().next().cloned().unwrap_or_default();
    for m in p.keys() {
        common.retain_mut(|(a, q)| match m.iter().find(|(b, _)| b == a) {
            Some(&(_, r)) => {
                *q = (*q).min(r);
                true
            }
            None => false,
        });
    }
    if p.len() < 2 || common.is_empty() {
        return flat;
    }
    let rest = sum(p
        .iter()
        .map(|(m, c)| {
            let m: Vec<(u32, i32)> = m
                .iter()
                .filter_map(|&(a, q)| {
                    let left = q - common.iter().find(|(b, _)| *b == a).map_or(0, |x| x.1);
                    (left != 0).then_some((a, left))
                })
                .collect();
            monomial(&m, *c)
        })
        .collect());
    let mut factors: Vec<(Form, i32)> = common
        .iter()
        .map(|&(a, q)| (forms[a as usize].clone(), q))
        .collect();
    factors.push((rest, 1));
    let factored = product(factors);
    if factored.cost() < flat.cost() {
        factored
    } else {
        flat
    }
}
