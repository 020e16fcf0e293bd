//! A trained model: named inputs and outputs, domain, workspace, and one or more networks that
//! share the inputs and whose outputs concatenate (SPEC §2).

mod bounded_json;
mod file;
mod front;
mod validate;
mod wire;

pub use bounded_json::MAX_META_VALUES;
pub use file::{FORMAT_NAME, FORMAT_VERSION, MAX_FILE_BYTES};
pub use front::{FrontEntry, LevelFace, NetworkFront, Pick, SearchRecord};
pub use validate::{MAX_LAYERS, MAX_LAYER_WIDTH};
pub(crate) use wire::network_to_file;

use crate::domain::{Domain, Workspace};
use crate::network::{Network, Scratch};

/// One network of a model and the model outputs it produces.
#[derive(Clone, Debug, PartialEq)]
pub struct SubNetwork {
    /// Model output index of each of the network's outputs, in order.
    pub outputs: Vec<usize>,
    /// The network; its inputs are the model's `[params..., time]`.
    pub network: Network,
}

/// A trained TP-EQLN model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Names of the task parameters, in network input order.
    pub params: Vec<String>,
    /// Name of the time input (after the parameters).
    pub time: String,
    /// Names of the outputs.
    pub outputs: Vec<String>,
    /// Feature box, training box and time range.
    pub domain: Domain,
    /// Workspace bounds, if the model has any.
    pub workspace: Option<Workspace>,
    /// The networks; together they produce every output exactly once.
    pub networks: Vec<SubNetwork>,
    /// Free-form training record (configuration, seed, metrics).
    pub training: serde_json::Value,
    /// Free-form metadata (tool and version).
    pub meta: serde_json::Value,
}

/// Reusable buffers for [`Model::predict_with`].
#[derive(Clone, Debug)]
pub struct ModelScratch {
    input: Vec<f64>,
    out: Vec<f64>,
    nets: Vec<Scratch>,
}

impl Model {
    /// A model of one network that produces every output, with no workspace and no training
    /// record: a hand-built model, or one generated for a test.
    pub fn single(
        params: Vec<String>,
        time: &str,
        outputs: Vec<String>,
        domain: Domain,
        network: Network,
    ) -> Model {
        Model {
            networks: vec![SubNetwork {
                outputs: (0..outputs.len()).collect(),
                network,
            }],
            params,
            time: time.into(),
            outputs,
            domain,
            workspace: None,
            training: serde_json::Value::Null,
            meta: serde_json::Value::Null,
        }
    }

    /// Buffers for allocation-free evaluation of this model.
    pub fn scratch(&self) -> ModelScratch {
        let widest = self
            .networks
            .iter()
            .map(|n| n.outputs.len())
            .max()
            .unwrap_or(0);
        ModelScratch {
            input: vec![0.0; self.params.len() + 1],
            out: vec![0.0; widest],
            nets: self
                .networks
                .iter()
                .map(|n| Scratch::new(&n.network))
                .collect(),
        }
    }

    /// Evaluates every output at `(gamma, t)` into `out`, allocating nothing.
    ///
    /// `gamma` must have one entry per parameter and `out` one per output (checked by slice
    /// bounds: a mismatch is a programming error and panics).
    pub fn predict_with(&self, gamma: &[f64], t: f64, scratch: &mut ModelScratch, out: &mut [f64]) {
        let n = self.params.len();
        scratch.input[..n].copy_from_slice(gamma);
        scratch.input[n] = t;
        for (sub, s) in self.networks.iter().zip(&mut scratch.nets) {
            let k = sub.outputs.len();
            sub.network
                .forward_with(&scratch.input, s, &mut scratch.out[..k]);
            for (&o, &v) in sub.outputs.iter().zip(&scratch.out[..k]) {
                out[o] = v;
            }
        }
    }

    /// Evaluates every output at `(gamma, t)`.
    pub fn predict(&self, gamma: &[f64], t: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        self.predict_with(gamma, t, &mut self.scratch(), &mut out);
        out
    }

    /// The feature box and the time range: the inputs' region the model is meant for.
    pub fn input_region(&self) -> Vec<crate::domain::Interval> {
        let mut r = self.domain.feature_box.clone();
        r.push(self.domain.time);
        r
    }

    /// Number of parameters that are not exactly zero, over all networks.
    pub fn nonzero_count(&self) -> usize {
        self.networks
            .iter()
            .map(|n| n.network.nonzero_count())
            .sum()
    }
}
