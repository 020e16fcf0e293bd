//! The two halves of lowering: which nodes depend on time, the state slots of the partially
//! evaluated form, and straight-line code for a set of roots (reading state slots where the
//! staging says so).

use eqln_core::expr::{Dag, Id, Node};

use super::{Function, Op, Operand, Unsupported};

/// Whether each node depends on input `time`.
pub(super) fn depends_on(dag: &Dag, time: usize) -> Vec<bool> {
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
pub(super) enum Slot {
    /// A time-independent node.
    Node(Id),
    /// Constant plus time-independent terms of a time-dependent sum.
    SumPart(Id),
    /// Product of the time-independent factors of a time-dependent product.
    ProductPart(Id),
}

impl Slot {
    pub(super) fn id(&self) -> Id {
        match self {
            Slot::Node(id) | Slot::SumPart(id) | Slot::ProductPart(id) => *id,
        }
    }
}

/// Which nodes (and node parts) come from the state.
pub(super) struct Staging {
    pub(super) node: Vec<Option<usize>>,
    pub(super) part: Vec<Option<usize>>,
}

impl Staging {
    pub(super) fn none(len: usize) -> Staging {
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
pub(super) fn straight_line(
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
pub(super) fn init_function(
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
    let mut f = straight_line(dag, &needed, &Staging::none(dag.len()), timed, params)?;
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
