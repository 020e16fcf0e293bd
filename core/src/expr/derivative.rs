//! Symbolic differentiation: the chain rule applied node by node through the normalising
//! constructors, so derivatives share sub-expressions with the function itself and with each
//! other, and terms that vanish (a parameter's derivative with respect to time) fold away.

use super::{Dag, Func, Id, Node};

impl Dag {
    /// `∂root/∂input` for every root in `roots`, added to this DAG (call [`Dag::compact`]
    /// after choosing the roots to keep).
    pub fn derivative(&mut self, roots: &[Id], input: usize) -> Vec<Id> {
        // Every node below the largest root, in order: children are always done first.
        let end = roots.iter().map(|r| r.0 as usize + 1).max().unwrap_or(0);
        let mut d: Vec<Id> = Vec::with_capacity(end);
        for i in 0..end {
            let node = self.nodes[i].clone();
            let di = match node {
                Node::Const(_) => self.constant_node(0.0),
                Node::Input(j) => self.constant_node(if j as usize == input { 1.0 } else { 0.0 }),
                Node::Sum(terms, _) => {
                    let ts: Vec<(Id, f64)> =
                        terms.iter().map(|(c, k)| (d[c.0 as usize], k.0)).collect();
                    self.sum(&ts, 0.0)
                }
                Node::Product(factors) => {
                    let mut ts = Vec::with_capacity(factors.len());
                    for (i, &(c, p)) in factors.iter().enumerate() {
                        let dc = d[c.0 as usize];
                        if self.constant(dc) == Some(0.0) {
                            continue;
                        }
                        let mut fs = factors.clone();
                        fs[i].1 = p - 1;
                        fs.push((dc, 1));
                        ts.push((self.product(&fs), f64::from(p)));
                    }
                    self.sum(&ts, 0.0)
                }
                Node::Apply(f, c) => {
                    let dc = d[c.0 as usize];
                    if self.constant(dc) == Some(0.0) {
                        self.constant_node(0.0)
                    } else {
                        let outer = self.func_derivative(f, c);
                        self.product(&[(outer, 1), (dc, 1)])
                    }
                }
            };
            d.push(di);
        }
        roots.iter().map(|r| d[r.0 as usize]).collect()
    }

    /// `f'(z)` as a node, written with the unit library's own functions.
    fn func_derivative(&mut self, f: Func, z: Id) -> Id {
        match f {
            Func::Sin => self.apply(Func::Cos, z),
            Func::Cos => {
                let s = self.apply(Func::Sin, z);
                self.sum(&[(s, -1.0)], 0.0)
            }
            // σ' = σ (1 − σ) = σ − σ²
            Func::Sigmoid => {
                let s = self.apply(Func::Sigmoid, z);
                let s2 = self.product(&[(s, 2)]);
                self.sum(&[(s, 1.0), (s2, -1.0)], 0.0)
            }
            // sech' = −sech · tanh
            Func::Sech => {
                let s = self.apply(Func::Sech, z);
                let t = self.apply(Func::Tanh, z);
                let st = self.product(&[(s, 1), (t, 1)]);
                self.sum(&[(st, -1.0)], 0.0)
            }
            // tanh' = sech²
            Func::Tanh => {
                let s = self.apply(Func::Sech, z);
                self.product(&[(s, 2)])
            }
            // exp' = exp
            Func::Exp => self.apply(Func::Exp, z),
            // (z^(−1/2))' = −½ z^(−3/2) = −½ invsqrt(z)³
            Func::InvSqrt => {
                let r = self.apply(Func::InvSqrt, z);
                let r3 = self.product(&[(r, 3)]);
                self.sum(&[(r3, -0.5)], 0.0)
            }
            // (1/z)' = −(1/z)²
            Func::Recip => {
                let r = self.apply(Func::Recip, z);
                let r2 = self.product(&[(r, 2)]);
                self.sum(&[(r2, -1.0)], 0.0)
            }
        }
    }
}
