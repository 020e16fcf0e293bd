//! Lowering the simplified DAG to straight-line single-assignment code: one statement per
//! non-trivial node, in node order (children before parents), each shared sub-expression
//! computed once. Every backend prints this one form, so the backends cannot drift apart.
//!
//! A [`Plan`] holds every function emitted for a model: `traj(gamma, t)` and, with
//! derivatives, `traj_dt` and `traj_dt2`; and the same split by partial evaluation on gamma —
//! `init(gamma)` computes every sub-expression that does not depend on time once, into a state
//! vector, and `eval(state, t)` computes only what depends on t.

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
    /// Slot `k` of the state computed by `init`.
    State(usize),
    /// The result of statement `k`.
    Local(usize),
}

/// What a statement computes. Backends print exactly this order of operations, and
/// [`crate::eval`] reproduces it, so the measured deviation is that of the printed code.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// `constant + c₁·a₁ + c₂·a₂ + …`, summed left to right (the constant omitted when zero;
    /// a coefficient ±1 is an addition or subtraction without a multiplication).
    Sum(f64, Vec<(f64, Operand)>),
    /// `a₁ · a₁ ⋯ a₂ ⋯`: each factor repeated by its power, multiplied left to right.
    Product(Vec<(Operand, u32)>),
    /// `f(a)`.
    Call(Func, Operand),
}

/// One straight-line function: statements, then one operand per output.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Function {
    /// Statement `k` defines local `k`.
    pub stmts: Vec<Op>,
    /// One operand per output.
    pub outputs: Vec<Operand>,
}

/// Operation counts of one call of a [`Function`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Cost {
    /// Additions, subtractions and multiplications of the statements themselves.
    pub arithmetic: usize,
    /// Calls of sin, cos, exp or tanh (sigmoid and sech are one exp each).
    pub transcendental: usize,
}

/// A node the straight-line form cannot express (a negative power, which no network produces).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the model cannot be written as straight-line code: {0}")]
pub struct Unsupported(pub String);

/// Everything emitted for one model.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Number of task parameters.
    pub params: usize,
    /// `traj(gamma, t)`, then with derivatives `traj_dt` and `traj_dt2`.
    pub direct: Vec<Function>,
    /// `init(gamma)`: its outputs are the state slots.
    pub init: Function,
    /// `eval(state, t)` for the same outputs as `direct`, in the same order.
    pub staged: Vec<Function>,
}

impl Plan {
    /// Lowers `dag` (inputs `[params..., time]`), with the first and second time derivatives
    /// when `derivatives` is set.
    pub fn new(dag: &Dag, derivatives: bool) -> Result<Plan, Unsupported> {
        let mut dag = dag.clone();
        let params = dag.inputs.saturating_sub(1);
        let mut root_sets = vec![dag.roots.clone()];
        if derivatives {
            let dt = dag.derivative(&dag.roots.clone(), params);
            let dt2 = dag.derivative(&dt, params);
            root_sets.push(dt);
            root_sets.push(dt2);
        }
        let timed = depends_on(&dag, params);
        let no_state = vec![None; dag.len()];
        let direct = root_sets
            .iter()
            .map(|roots| lower(&dag, roots, &no_state, params))
            .collect::<Result<Vec<_>, _>>()?;

        // State: every time-independent, non-constant node that a time-dependent node (or an
        // output directly) reads.
        let mut state_slot: Vec<Option<usize>> = vec![None; dag.len()];
        let mut seen = vec![false; dag.len()];
        let mut stack: Vec<Id> = root_sets.iter().flatten().copied().collect();
        while let Some(id) = stack.pop() {
            let i = id.0 as usize;
            if std::mem::replace(&mut seen[i], true) {
                continue;
            }
            if matches!(dag.node(id), Node::Const(_)) {
                continue;
            }
            if timed[i] {
                stack.extend(dag.node(id).children());
            } else {
                state_slot[i] = Some(0);
            }
        }
        let mut state_ids = Vec::new();
        for (i, slot) in state_slot.iter_mut().enumerate() {
            if slot.is_some() {
                *slot = Some(state_ids.len());
                state_ids.push(Id(i as u32));
            }
        }
        let init = lower(&dag, &state_ids, &no_state, params)?;
        let staged = root_sets
            .iter()
            .map(|roots| lower(&dag, roots, &state_slot, params))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Plan {
            params,
            direct,
            init,
            staged,
        })
    }

    /// Number of outputs per function.
    pub fn outputs(&self) -> usize {
        self.direct[0].outputs.len()
    }

    /// Number of state slots of the partially evaluated form.
    pub fn state_len(&self) -> usize {
        self.init.outputs.len()
    }
}

/// Whether each node depends on input `time`.
fn depends_on(dag: &Dag, time: usize) -> Vec<bool> {
    let mut timed: Vec<bool> = Vec::with_capacity(dag.len());
    for node in dag.nodes() {
        let t = match node {
            Node::Input(i) => *i as usize == time,
            other => other.children().iter().any(|c| timed[c.0 as usize]),
        };
        timed.push(t);
    }
    timed
}

/// Straight-line code for `roots`, reading nodes with a state slot from the state instead of
/// computing them.
fn lower(
    dag: &Dag,
    roots: &[Id],
    state: &[Option<usize>],
    params: usize,
) -> Result<Function, Unsupported> {
    let mut reached = vec![false; dag.len()];
    let mut stack: Vec<Id> = roots.to_vec();
    while let Some(id) = stack.pop() {
        let i = id.0 as usize;
        if std::mem::replace(&mut reached[i], true) || state[i].is_some() {
            continue;
        }
        stack.extend(dag.node(id).children());
    }
    let mut operand: Vec<Operand> = vec![Operand::Const(0.0); dag.len()];
    let mut stmts = Vec::new();
    for (i, node) in dag.nodes().iter().enumerate() {
        if !reached[i] {
            continue;
        }
        if let Some(k) = state[i] {
            operand[i] = Operand::State(k);
            continue;
        }
        let of = |id: &Id| operand[id.0 as usize];
        let op = match node {
            Node::Const(c) => {
                operand[i] = Operand::Const(c.0);
                continue;
            }
            Node::Input(j) => {
                let j = *j as usize;
                operand[i] = if j < params {
                    Operand::Param(j)
                } else {
                    Operand::Time
                };
                continue;
            }
            Node::Sum(terms, k) => {
                Op::Sum(k.0, terms.iter().map(|(id, c)| (c.0, of(id))).collect())
            }
            Node::Product(factors) => {
                let mut fs = Vec::with_capacity(factors.len());
                for (id, p) in factors {
                    let p = u32::try_from(*p)
                        .map_err(|_| Unsupported(format!("negative power {p}")))?;
                    fs.push((of(id), p));
                }
                Op::Product(fs)
            }
            Node::Apply(f, c) => Op::Call(*f, of(c)),
        };
        stmts.push(op);
        operand[i] = Operand::Local(stmts.len() - 1);
    }
    let outputs = roots.iter().map(|r| operand[r.0 as usize]).collect();
    Ok(Function { stmts, outputs })
}

impl Function {
    /// Operation counts of one call.
    pub fn cost(&self) -> Cost {
        let mut cost = Cost::default();
        for op in &self.stmts {
            match op {
                Op::Sum(k, terms) => {
                    cost.arithmetic += terms.iter().filter(|(c, _)| c.abs() != 1.0).count();
                    cost.arithmetic += terms.len() - usize::from(*k == 0.0);
                }
                Op::Product(fs) => {
                    cost.arithmetic += fs.iter().map(|(_, p)| *p as usize).sum::<usize>() - 1;
                }
                Op::Call(..) => cost.transcendental += 1,
            }
        }
        cost
    }

    /// Which functions the statements call.
    pub fn calls(&self) -> impl Iterator<Item = Func> + '_ {
        self.stmts.iter().filter_map(|op| match op {
            Op::Call(f, _) => Some(*f),
            _ => None,
        })
    }
}
