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

    /// Every root at `points` points at once, node by node over the block (as numpy evaluates
    /// an expression, so that each operation is one tight loop): `input(p, i)` is input `i` of
    /// point `p`, `out` receives the roots row-major (`points × roots`), and `scratch` holds
    /// the nodes' values (`nodes × points`, resized as needed). Each point's arithmetic is
    /// [`Dag::node_values`]'s, in the same order, so the results are the same bit for bit.
    pub fn block_values(
        &self,
        points: usize,
        input: impl Fn(usize, usize) -> f64,
        scratch: &mut Vec<f64>,
        out: &mut [f64],
    ) {
        let m = points;
        scratch.clear();
        scratch.resize(self.len() * m, 0.0);
        for (n, node) in self.nodes().iter().enumerate() {
            let (done, rest) = scratch.split_at_mut(n * m);
            let row = &mut rest[..m];
            let child = |id: super::Id| &done[id.0 as usize * m..(id.0 as usize + 1) * m];
            match node {
                Node::Const(c) => row.fill(c.0),
                Node::Input(i) => {
                    for (p, x) in row.iter_mut().enumerate() {
                        *x = input(p, *i as usize);
                    }
                }
                Node::Sum(terms, k) => {
                    row.fill(k.0);
                    for (id, c) in terms {
                        for (x, v) in row.iter_mut().zip(child(*id)) {
                            *x += c.0 * v;
                        }
                    }
                }
                Node::Product(factors) => {
                    row.fill(1.0);
                    for (id, power) in factors {
                        let values = child(*id);
                        // powi(v, 1) is v and powi(v, 2) is v·v exactly; the loops without the
                        // call vectorise.
                        match power {
                            1 => row.iter_mut().zip(values).for_each(|(x, v)| *x *= v),
                            2 => row.iter_mut().zip(values).for_each(|(x, v)| *x *= v * v),
                            p => row
                                .iter_mut()
                                .zip(values)
                                .for_each(|(x, v)| *x *= f64::powi(*v, *p)),
                        }
                    }
                }
                Node::Apply(f, c) => {
                    for (x, v) in row.iter_mut().zip(child(*c)) {
                        *x = f.eval(*v);
                    }
                }
            }
        }
        let d = self.roots.len();
        for (r, root) in self.roots.iter().enumerate() {
            let values = &scratch[root.0 as usize * m..(root.0 as usize + 1) * m];
            for (p, v) in values.iter().enumerate() {
                out[p * d + r] = *v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::model_dag;
    use crate::expr::random::random_model;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_block_gives_each_points_values_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..20 {
            let model = random_model(&mut rng);
            let dag = model_dag(&model);
            let k = dag.inputs;
            let points: Vec<Vec<f64>> = (0..37)
                .map(|p| (0..k).map(|i| 0.3 * p as f64 - 0.7 * i as f64).collect())
                .collect();
            let d = dag.roots.len();
            let mut out = vec![0.0; points.len() * d];
            let mut scratch = Vec::new();
            dag.block_values(points.len(), |p, i| points[p][i], &mut scratch, &mut out);
            for (p, x) in points.iter().enumerate() {
                let want = dag.root_values(x);
                for (a, b) in out[p * d..(p + 1) * d].iter().zip(&want) {
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{a} vs {b}"
                    );
                }
            }
        }
    }
}
