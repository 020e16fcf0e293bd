//! The reference evaluator: the semantics every printer and backend is tested against.

use super::{Dag, Node};

impl Dag {
    /// Value of every node at `inputs` (`[params..., t]`), in node order.
    pub fn node_values(&self, inputs: &[f64]) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.len());
        for node in self.nodes() {
            let x = match node {
                Node::Const(c) => c.0,
                Node::Input(i) => inputs[*i as usize],
                Node::Sum(terms, k) => terms
                    .iter()
                    .fold(k.0, |acc, (id, c)| acc + c.0 * v[id.0 as usize]),
                Node::Product(factors) => factors
                    .iter()
                    .fold(1.0, |acc, (id, p)| acc * f64::powi(v[id.0 as usize], *p)),
                Node::Apply(f, c) => f.eval(v[c.0 as usize]),
            };
            v.push(x);
        }
        v
    }

    /// Value of every root at `inputs`.
    pub fn root_values(&self, inputs: &[f64]) -> Vec<f64> {
        let v = self.node_values(inputs);
        self.roots.iter().map(|r| v[r.0 as usize]).collect()
    }
}
