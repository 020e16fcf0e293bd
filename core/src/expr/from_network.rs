//! A model's networks as one expression DAG, one root per model output.

use super::{Dag, Func, Id};
use crate::model::Model;
use crate::network::Network;
use crate::units::UnitKind;

/// The model as a simplified DAG: every output a root, zero (pruned) weights absent, constants
/// folded, linear chains merged, and nothing stored that no output uses.
pub fn model_dag(model: &Model) -> Dag {
    let inputs = model.params.len() + 1;
    let mut dag = Dag::new(inputs);
    let input_ids: Vec<Id> = (0..inputs).map(|i| dag.input(i)).collect();
    let mut roots = vec![Id(0); model.outputs.len()];
    for sub in &model.networks {
        let outs = network_into(&mut dag, &sub.network, &input_ids);
        for (&o, id) in sub.outputs.iter().zip(outs) {
            roots[o] = id;
        }
    }
    dag.roots = roots;
    dag.compact()
}

/// Adds one network's expressions to `dag`, returning one id per network output.
pub fn network_into(dag: &mut Dag, net: &Network, inputs: &[Id]) -> Vec<Id> {
    let mut y: Vec<Id> = inputs.to_vec();
    let layers = net.architecture().hidden.len();
    for l in 0..=layers {
        let shape = net.shapes()[l];
        let bias = net.bias(l).to_vec();
        let z: Vec<Id> = (0..shape.rows)
            .map(|r| {
                let terms: Vec<(Id, f64)> = y
                    .iter()
                    .zip(net.weight_row(l, r))
                    .map(|(&id, &w)| (id, w))
                    .collect();
                dag.sum(&terms, bias[r])
            })
            .collect();
        if l == layers {
            return z;
        }
        let counts = net.architecture().hidden[l];
        let mut next = Vec::with_capacity(counts.outputs());
        for block in counts.blocks() {
            for i in 0..block.count {
                let p = block.pre + i * block.width();
                let id = match block.kind {
                    UnitKind::Id => z[p],
                    UnitKind::Sin => dag.apply(Func::Sin, z[p]),
                    UnitKind::Cos => dag.apply(Func::Cos, z[p]),
                    UnitKind::Sigmoid => dag.apply(Func::Sigmoid, z[p]),
                    UnitKind::Sech => dag.apply(Func::Sech, z[p]),
                    UnitKind::Tanh => dag.apply(Func::Tanh, z[p]),
                    UnitKind::Mul => dag.product(&[(z[p], 1), (z[p + 1], 1)]),
                    UnitKind::Exp => dag.apply(Func::Exp, z[p]),
                    UnitKind::Square => dag.product(&[(z[p], 2)]),
                    UnitKind::Gauss => {
                        let sq = dag.product(&[(z[p], 2)]);
                        let arg = dag.sum(&[(sq, -1.0)], 0.0);
                        dag.apply(Func::Exp, arg)
                    }
                    UnitKind::Div => {
                        // a / √(1 + b²) = a · invsqrt(1 + b²).
                        let b2 = dag.product(&[(z[p + 1], 2)]);
                        let under = dag.sum(&[(b2, 1.0)], 1.0);
                        let r = dag.apply(Func::InvSqrt, under);
                        dag.product(&[(z[p], 1), (r, 1)])
                    }
                    UnitKind::Recip => dag.apply(Func::Recip, z[p]),
                };
                next.push(id);
            }
        }
        y = next;
    }
    y
}
