//! Lowering the simplified DAG to straight-line single-assignment code: one statement per
//! non-trivial node, in node order (children before parents), each shared sub-expression
//! computed once. Every backend prints this one form, so the backends cannot drift apart.
//!
//! A [`Plan`] holds every function emitted for a model: `traj(gamma, t)` and, with
//! derivatives, `traj_dt` and `traj_dt2`; and the same split by partial evaluation on gamma —
//! `init(gamma)` computes every sub-expression that does not depend on time once, into a state
//! vector — including the time-independent part of every mixed sum and product — and
//! `eval(state, t)` computes only what depends on t. Hoisting a part reassociates the sum when
//! time-independent terms do not all come first, so `eval` equals `traj` to rounding, and bit
//! for bit whenever they do.

mod staging;
#[cfg(test)]
mod tests;

use eqln_core::expr::{Dag, Func, Id, Node};
use staging::{depends_on, init_function, straight_line, Slot, Staging};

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
    /// Calls of sin, cos, exp, tanh or 1/sqrt (sigmoid and sech are one exp each).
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
        let none = Staging::none(dag.len());
        let direct = root_sets
            .iter()
            .map(|roots| straight_line(&dag, roots, &none, &timed, params))
            .collect::<Result<Vec<_>, _>>()?;

        // State: every time-independent, non-constant node that a time-dependent node (or an
        // output directly) reads; and the time-independent part of every time-dependent sum
        // (constant and terms) and product (factors), so that `eval` does not recompute a
        // `c · gamma` inside `c · gamma + d · t`.
        let mut staging = Staging::none(dag.len());
        let mut slots: Vec<Slot> = Vec::new();
        let mut seen = vec![false; dag.len()];
        let mut stack: Vec<Id> = root_sets.iter().flatten().copied().collect();
        let mut pending: Vec<Slot> = Vec::new();
        while let Some(id) = stack.pop() {
            let i = id.0 as usize;
            if std::mem::replace(&mut seen[i], true) {
                continue;
            }
            match dag.node(id) {
                Node::Const(_) => {}
                _ if !timed[i] => pending.push(Slot::Node(id)),
                Node::Sum(terms, _) => {
                    if terms.iter().any(|(c, _)| !timed[c.0 as usize]) {
                        pending.push(Slot::SumPart(id));
                    }
                    stack.extend(timed_ids(terms.iter().map(|t| t.0), &timed));
                }
                Node::Product(factors) => {
                    let fixed: i32 = factors
                        .iter()
                        .filter(|(c, _)| !timed[c.0 as usize])
                        .map(|f| f.1)
                        .sum();
                    // One fixed factor is a state read either way.
                    if fixed >= 2 {
                        pending.push(Slot::ProductPart(id));
                        stack.extend(timed_ids(factors.iter().map(|f| f.0), &timed));
                    } else {
                        stack.extend(factors.iter().map(|f| f.0));
                    }
                }
                node => stack.extend(node.children()),
            }
        }
        // Slots in node order, so the output does not depend on the traversal.
        pending.sort_by_key(|s| (s.id(), !matches!(s, Slot::Node(_))));
        for slot in pending {
            let i = slot.id().0 as usize;
            match slot {
                Slot::Node(_) => staging.node[i] = Some(slots.len()),
                Slot::SumPart(_) | Slot::ProductPart(_) => staging.part[i] = Some(slots.len()),
            }
            slots.push(slot);
        }
        let init = init_function(&dag, &slots, &timed, params)?;
        let staged = root_sets
            .iter()
            .map(|roots| straight_line(&dag, roots, &staging, &timed, params))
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

/// The ids among `ids` that depend on time.
fn timed_ids<'a>(
    ids: impl Iterator<Item = Id> + 'a,
    timed: &'a [bool],
) -> impl Iterator<Item = Id> + 'a {
    ids.filter(|id| timed[id.0 as usize])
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

    /// Whether any statement or output reads an operand that `want` accepts.
    pub fn reads(&self, want: fn(&Operand) -> bool) -> bool {
        self.outputs.iter().any(want)
            || self.stmts.iter().any(|op| match op {
                Op::Sum(_, terms) => terms.iter().any(|(_, o)| want(o)),
                Op::Product(fs) => fs.iter().any(|(o, _)| want(o)),
                Op::Call(_, o) => want(o),
            })
    }

    /// Which functions the statements call.
    pub fn calls(&self) -> impl Iterator<Item = Func> + '_ {
        self.stmts.iter().filter_map(|op| match op {
            Op::Call(f, _) => Some(*f),
            _ => None,
        })
    }
}
