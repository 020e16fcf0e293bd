//! Symbolic expressions of a model: an arena of hash-consed nodes (egg-style), children stored
//! before parents, so a shared sub-expression is stored once and the node order is already the
//! order of straight-line code.
//!
//! Normalisation happens as nodes are inserted ([`Dag::sum`], [`Dag::product`], [`Dag::apply`]):
//! constants fold, sums flatten and combine like terms, zero terms vanish, products merge powers
//! and pull constants out. Building a pruned network through these constructors is therefore
//! already simplification; [`Dag::compact`] then drops what no root uses.

mod build;
mod derivative;
mod eval;
mod from_network;
pub mod interval;
pub mod poly;
pub mod random;

pub use from_network::{model_dag, network_into};

use std::collections::HashMap;

/// Index of a node in a [`Dag`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

/// A unary function of the unit library.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// `sin z`.
    Sin,
    /// `cos z`.
    Cos,
    /// `1 / (1 + e^-z)`.
    Sigmoid,
    /// `2 / (e^z + e^-z)`.
    Sech,
    /// `(e^z - e^-z) / (e^z + e^-z)`: the MLP baseline's unit; it appears in derivatives of
    /// `sech`.
    Tanh,
    /// `e^z`.
    Exp,
    /// `1 / √z`: the denominator of the analytic-quotient division unit, `√(1 + b²)`, and
    /// its derivatives.
    InvSqrt,
    /// `1 / z`: the reciprocal unit.
    Recip,
}

impl Func {
    /// The function's value.
    pub fn eval(self, z: f64) -> f64 {
        match self {
            Func::Sin => z.sin(),
            Func::Cos => z.cos(),
            Func::Sigmoid => crate::units::sigmoid(z),
            Func::Sech => crate::units::sech(z),
            Func::Tanh => z.tanh(),
            Func::Exp => z.exp(),
            Func::InvSqrt => 1.0 / z.sqrt(),
            Func::Recip => 1.0 / z,
        }
    }

    /// Name in text output.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Sigmoid => "σ",
            Func::Sech => "sech",
            Func::Tanh => "tanh",
            Func::Exp => "exp",
            Func::InvSqrt => "1/√",
            Func::Recip => "1/",
        }
    }
}

/// An f64 compared and hashed by its bits, so constants can key the hash-consing table.
///
/// Equality is by bits, not by `==`: a NaN constant equals itself (so `Eq` holds), and the
/// two zeros, which are equal values, are one key.
#[derive(Clone, Copy, Debug)]
pub struct Value(pub f64);

impl Value {
    /// The bits equality and hashing use: those of the value, with −0 as +0.
    fn key(self) -> u64 {
        if self.0 == 0.0 {
            0
        } else {
            self.0.to_bits()
        }
    }
}

impl PartialEq for Value {
    fn eq(&self, other: &Value) -> bool {
        self.key() == other.key()
    }
}

impl Eq for Value {}

impl std::hash::Hash for Value {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.key().hash(state);
    }
}

/// One node of the expression DAG.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant.
    Const(Value),
    /// Input `i` of the model: parameters first, then time.
    Input(u32),
    /// `constant + Σ coefficient · child`, children distinct, sorted, coefficients non-zero.
    Sum(Vec<(Id, Value)>, Value),
    /// `Π child ^ power`, children distinct, sorted, none constant, powers non-zero.
    Product(Vec<(Id, i32)>),
    /// `f(child)`, the child not constant.
    Apply(Func, Id),
}

impl Node {
    /// The node's children.
    pub fn children(&self) -> Vec<Id> {
        match self {
            Node::Const(_) | Node::Input(_) => Vec::new(),
            Node::Sum(terms, _) => terms.iter().map(|t| t.0).collect(),
            Node::Product(factors) => factors.iter().map(|f| f.0).collect(),
            Node::Apply(_, c) => vec![*c],
        }
    }
}

/// A hash-consed expression DAG with one root per model output.
#[derive(Clone, Debug, Default)]
pub struct Dag {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// One root per output.
    pub roots: Vec<Id>,
    /// Number of model inputs (parameters + time).
    pub inputs: usize,
}

impl Dag {
    /// An empty DAG over `inputs` inputs.
    pub fn new(inputs: usize) -> Dag {
        Dag {
            inputs,
            ..Dag::default()
        }
    }

    /// All nodes, children before parents.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node at `id`.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the DAG has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Inserts a node as it is (already normalised), returning the existing id for a duplicate.
    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        debug_assert!(
            node.children()
                .iter()
                .all(|c| (c.0 as usize) < self.nodes.len()),
            "children must come before parents"
        );
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    /// The constant value of a node, if it is a constant.
    pub fn constant(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(v) => Some(v.0),
            _ => None,
        }
    }

    /// Rebuilds the DAG keeping only nodes reachable from the roots, in the same order.
    pub fn compact(&self) -> Dag {
        let mut used = vec![false; self.nodes.len()];
        for r in &self.roots {
            used[r.0 as usize] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if used[i] {
                for c in self.nodes[i].children() {
                    used[c.0 as usize] = true;
                }
            }
        }
        let mut map = vec![Id(u32::MAX); self.nodes.len()];
        let mut out = Dag::new(self.inputs);
        for (i, node) in self.nodes.iter().enumerate() {
            if !used[i] {
                continue;
            }
            let remap = |id: &Id| map[id.0 as usize];
            let node = match node {
                Node::Sum(t, c) => Node::Sum(t.iter().map(|(id, v)| (remap(id), *v)).collect(), *c),
                Node::Product(f) => {
                    Node::Product(f.iter().map(|(id, p)| (remap(id), *p)).collect())
                }
                Node::Apply(f, c) => Node::Apply(*f, remap(c)),
                other => other.clone(),
            };
            map[i] = out.intern(node);
        }
        out.roots = self.roots.iter().map(|r| map[r.0 as usize]).collect();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hash_of(v: Value) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        v.hash(&mut h);
        h.finish()
    }

    #[test]
    fn values_compare_by_bits() {
        let nan = Value(f64::NAN);
        assert_eq!(nan, nan, "a NaN constant is one key");
        assert_eq!(Value(0.0), Value(-0.0));
        assert_eq!(hash_of(Value(0.0)), hash_of(Value(-0.0)));
        assert_ne!(Value(1.0), Value(1.0 + f64::EPSILON));
        assert_ne!(Value(1.0), nan);
        // A NaN constant interns once.
        let mut dag = Dag::new(1);
        let a = dag.intern(Node::Const(nan));
        let b = dag.intern(Node::Const(Value(f64::NAN)));
        assert_eq!(a, b);
    }
}
