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
            .map(|roots| lower(&dag, roots, &none, &timed, params))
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
                    stack.extend(
                        terms
                            .iter()
                            .filter(|(c, _)| timed[c.0 as usize])
                            .map(|t| t.0),
                    );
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
                        stack.extend(
                            factors
                                .iter()
                                .filter(|(c, _)| timed[c.0 as usize])
                                .map(|f| f.0),
                        );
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
            .map(|roots| lower(&dag, roots, &staging, &timed, params))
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

/// A value the partially evaluated form keeps in its state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    /// A time-independent node.
    Node(Id),
    /// Constant plus time-independent terms of a time-dependent sum.
    SumPart(Id),
    /// Product of the time-independent factors of a time-dependent product.
    ProductPart(Id),
}

impl Slot {
    fn id(&self) -> Id {
        match self {
            Slot::Node(id) | Slot::SumPart(id) | Slot::ProductPart(id) => *id,
        }
    }
}

/// Which nodes (and node parts) come from the state.
struct Staging {
    node: Vec<Option<usize>>,
    part: Vec<Option<usize>>,
}

impl Staging {
    fn none(len: usize) -> Staging {
        Staging {
            node: vec![None; len],
            part: vec![None; len],
        }
    }
}

fn power(p: i32) -> Result<u32, Unsupported> {
    u32::try_from(p).map_err(|_| Unsupported(format!("negative power {p}")))
}

/// Straight-line code for `roots`, reading state slots instead of computing them.
fn lower(
    dag: &Dag,
    roots: &[Id],
    staging: &Staging,
    timed: &[bool],
    params: usize,
) -> Result<Function, Unsupported> {
    let mut reached = vec![false; dag.len()];
    let mut stack: Vec<Id> = roots.to_vec();
    while let Some(id) = stack.pop() {
        let i = id.0 as usize;
        if std::mem::replace(&mut reached[i], true) || staging.node[i].is_some() {
            continue;
        }
        let children = dag.node(id).children();
        if staging.part[i].is_some() {
            stack.extend(children.into_iter().filter(|c| timed[c.0 as usize]));
        } else {
            stack.extend(children);
        }
    }
    let mut operand: Vec<Operand> = vec![Operand::Const(0.0); dag.len()];
    let mut stmts = Vec::new();
    for (i, node) in dag.nodes().iter().enumerate() {
        if !reached[i] {
            continue;
        }
        if let Some(k) = staging.node[i] {
            operand[i] = Operand::State(k);
            continue;
        }
        let of = |id: &Id| operand[id.0 as usize];
        let part = staging.part[i];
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
            Node::Sum(terms, k) => match part {
                None => Op::Sum(k.0, terms.iter().map(|(id, c)| (c.0, of(id))).collect()),
                Some(slot) => {
                    let mut ts = vec![(1.0, Operand::State(slot))];
                    ts.extend(
                        terms
                            .iter()
                            .filter(|(id, _)| timed[id.0 as usize])
                            .map(|(id, c)| (c.0, of(id))),
                    );
                    Op::Sum(0.0, ts)
                }
            },
            Node::Product(factors) => {
                let mut fs = Vec::with_capacity(factors.len());
                if let Some(slot) = part {
                    fs.push((Operand::State(slot), 1));
                }
                for (id, p) in factors {
                    if part.is_none() || timed[id.0 as usize] {
                        fs.push((of(id), power(*p)?));
                    }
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

/// `init(gamma)`: computes every state slot.
fn init_function(
    dag: &Dag,
    slots: &[Slot],
    timed: &[bool],
    params: usize,
) -> Result<Function, Unsupported> {
    // Everything the slots read, computed as ordinary time-independent code.
    let mut needed: Vec<Id> = Vec::new();
    for slot in slots {
        match slot {
            Slot::Node(id) => needed.push(*id),
            Slot::SumPart(id) | Slot::ProductPart(id) => needed.extend(
                dag.node(*id)
                    .children()
                    .into_iter()
                    .filter(|c| !timed[c.0 as usize]),
            ),
        }
    }
    let mut f = lower(dag, &needed, &Staging::none(dag.len()), timed, params)?;
    let value: std::collections::HashMap<Id, Operand> = needed
        .iter()
        .copied()
        .zip(f.outputs.iter().copied())
        .collect();
    let mut outputs = Vec::with_capacity(slots.len());
    for slot in slots {
        let operand = match (slot, dag.node(slot.id())) {
            (Slot::Node(id), _) => value[id],
            (Slot::SumPart(_), Node::Sum(terms, k)) => {
                let ts = terms
                    .iter()
                    .filter(|(c, _)| !timed[c.0 as usize])
                    .map(|(c, v)| (v.0, value[c]))
                    .collect();
                f.stmts.push(Op::Sum(k.0, ts));
                Operand::Local(f.stmts.len() - 1)
            }
            (Slot::ProductPart(_), Node::Product(factors)) => {
                let mut fs = Vec::new();
                for (c, p) in factors.iter().filter(|(c, _)| !timed[c.0 as usize]) {
                    fs.push((value[c], power(*p)?));
                }
                f.stmts.push(Op::Product(fs));
                Operand::Local(f.stmts.len() - 1)
            }
            _ => return Err(Unsupported("inconsistent state slot".into())),
        };
        outputs.push(operand);
    }
    f.outputs = outputs;
    Ok(f)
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
