//! Lowering the simplified DAG to straight-line single-assignment code: one statement per
//! non-trivial node, in node order (children before parents), each shared sub-expression
//! computed once. Every backend prints this one form, so the backends cannot drift apart.

use eqln_core::expr::{Dag, Func, Id, Node};

/// A value a statement reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Operand {
    /// A constant literal.
    Const(f64),
    /// Task parameter `i` (`gamma[i]`).
    Param(usize),
    /// The time input.
    Time,
    /// The result of statement `k`.
    Local(usize),
}

/// What a statement computes. The evaluation order is exactly that of the reference
/// evaluator in `eqln-core`, so a backend that prints it left to right reproduces it.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// `constant + c₁·a₁ + c₂·a₂ + …`, summed left to right.
    Sum(f64, Vec<(f64, Operand)>),
    /// `a₁^p₁ · a₂^p₂ · …`, multiplied left to right (powers are positive).
    Product(Vec<(Operand, u32)>),
    /// `f(a)`.
    Call(Func, Operand),
}

/// A straight-line program computing every output of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// Number of task parameters.
    pub params: usize,
    /// Statement `k` defines local `k`.
    pub stmts: Vec<Op>,
    /// One operand per output.
    pub outputs: Vec<Operand>,
}

/// A node the straight-line form cannot express (a negative power, which no network produces).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported(pub String);

/// Lowers `dag` (whose inputs are `[params..., time]`).
pub fn schedule(dag: &Dag) -> Result<Program, Unsupported> {
    let params = dag.inputs.saturating_sub(1);
    let mut operand: Vec<Operand> = Vec::with_capacity(dag.len());
    let mut stmts = Vec::new();
    let of = |operand: &[Operand], id: &Id| operand[id.0 as usize];
    for node in dag.nodes() {
        let o = match node {
            Node::Const(c) => Operand::Const(c.0),
            Node::Input(i) if (*i as usize) < params => Operand::Param(*i as usize),
            Node::Input(_) => Operand::Time,
            Node::Sum(terms, k) => {
                let terms = terms
                    .iter()
                    .map(|(id, c)| (c.0, of(&operand, id)))
                    .collect();
                stmts.push(Op::Sum(k.0, terms));
                Operand::Local(stmts.len() - 1)
            }
            Node::Product(factors) => {
                let mut fs = Vec::with_capacity(factors.len());
                for (id, p) in factors {
                    let p = u32::try_from(*p)
                        .map_err(|_| Unsupported(format!("negative power {p}")))?;
                    fs.push((of(&operand, id), p));
                }
                stmts.push(Op::Product(fs));
                Operand::Local(stmts.len() - 1)
            }
            Node::Apply(f, c) => {
                stmts.push(Op::Call(*f, of(&operand, c)));
                Operand::Local(stmts.len() - 1)
            }
        };
        operand.push(o);
    }
    let outputs = dag.roots.iter().map(|r| operand[r.0 as usize]).collect();
    Ok(Program {
        params,
        stmts,
        outputs,
    })
}

impl Program {
    /// Evaluates the program in f64 exactly as a backend prints it (the reference for tests).
    pub fn evaluate(&self, gamma: &[f64], t: f64) -> Vec<f64> {
        let mut locals: Vec<f64> = Vec::with_capacity(self.stmts.len());
        let read = |locals: &[f64], o: &Operand| match o {
            Operand::Const(c) => *c,
            Operand::Param(i) => gamma[*i],
            Operand::Time => t,
            Operand::Local(k) => locals[*k],
        };
        for op in &self.stmts {
            let v = match op {
                Op::Sum(k, terms) => terms
                    .iter()
                    .fold(*k, |acc, (c, o)| acc + c * read(&locals, o)),
                Op::Product(fs) => fs
                    .iter()
                    .fold(1.0, |acc, (o, p)| acc * read(&locals, o).powi(*p as i32)),
                Op::Call(f, o) => f.eval(read(&locals, o)),
            };
            locals.push(v);
        }
        self.outputs.iter().map(|o| read(&locals, o)).collect()
    }

    /// Counts of (additions and multiplications, transcendental calls) per evaluation.
    pub fn cost(&self) -> (usize, usize) {
        let mut arith = 0;
        let mut calls = 0;
        for op in &self.stmts {
            match op {
                Op::Sum(k, terms) => {
                    arith += terms.iter().filter(|(c, _)| c.abs() != 1.0).count();
                    arith += terms.len() - usize::from(*k == 0.0);
                }
                Op::Product(fs) => {
                    arith += fs.iter().map(|(_, p)| *p as usize).sum::<usize>() - 1;
                }
                Op::Call(..) => calls += 1,
            }
        }
        (arith, calls)
    }
}
