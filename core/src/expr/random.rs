//! Random models for property tests, fuzzing and benchmarks: 1–3 hidden layers of random unit
//! counts, about a third of the parameters pruned to exactly zero, the rest in [−1.5, 1.5].
//!
//! With `exp` among the units a random network can overflow, or reach magnitudes whose
//! rounding no comparison can tell from a bug; draws in which any sub-expression leaves
//! ±[`RANDOM_MODEL_BOUND`] on a grid over `[−3, 3]` in every input are redrawn.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::domain::Domain;
use crate::model::Model;
use crate::network::{Architecture, Network};
use crate::units::{UnitCounts, UnitKind};

/// Largest magnitude of any sub-expression of a random model on its probe grid.
pub const RANDOM_MODEL_BOUND: f64 = 1e3;

/// A random model: 1–3 hidden layers of random unit counts, about a third of the weights
/// pruned to exactly zero, the rest of mixed magnitude; every sub-expression (node of its
/// simplified DAG) within [`RANDOM_MODEL_BOUND`] on a 7-point grid per input over
/// `[−3, 3]`, which holds the feature box `[−1, 1]`, the time range `[0, 1]` and the points
/// tests evaluate at.
pub fn random_model(rng: &mut ChaCha8Rng) -> Model {
    loop {
        let m = draw(rng);
        if moderate(&m) {
            return m;
        }
    }
}

fn moderate(m: &Model) -> bool {
    let dag = super::model_dag(m);
    let region = vec![[-3.0, 3.0]; m.params.len() + 1];
    crate::domain::grid_points(&region, 7).iter().all(|x| {
        dag.node_values(x)
            .iter()
            .all(|v| v.is_finite() && v.abs() <= RANDOM_MODEL_BOUND)
    })
}

fn draw(rng: &mut ChaCha8Rng) -> Model {
    let params = rng.random_range(0..=3usize);
    let outputs = rng.random_range(1..=3usize);
    let layers = rng.random_range(1..=3usize);
    let hidden: Vec<UnitCounts> = (0..layers)
        .map(|_| loop {
            let mut c = UnitCounts::default();
            // Not the reciprocal: random weights put its pole inside the box.
            for kind in UnitKind::ALL.into_iter().filter(|&k| k != UnitKind::Recip) {
                *c.get_mut(kind) = rng.random_range(0..=2usize);
            }
            if c.outputs() > 0 {
                break c;
            }
        })
        .collect();
    let arch = Architecture {
        inputs: params + 1,
        hidden,
        outputs,
    };
    let mut net = Network::zeros(arch);
    let prune = rng.random_range(0.0..0.7);
    for p in net.params_mut() {
        *p = if rng.random::<f64>() < prune {
            0.0
        } else {
            rng.random_range(-1.5..1.5)
        };
    }
    let domain = Domain {
        feature_box: vec![[-1.0, 1.0]; params],
        training_box: vec![[-0.5, 0.5]; params],
        time: [0.0, 1.0],
    };
    Model::single(
        (0..params).map(|i| format!("g{}", i + 1)).collect(),
        "t",
        (0..outputs).map(|i| format!("y{i}")).collect(),
        domain,
        net,
    )
}
