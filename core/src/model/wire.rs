//! The model file's JSON shape (format version 1, docs/model-format.md): the serde types that
//! reading, validating and writing share, and a network's conversion to and from its record.

use serde::{Deserialize, Serialize};

use crate::domain::Interval;
use crate::network::Network;
use crate::units::UnitCounts;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ModelFile {
    pub format: String,
    pub version: u64,
    pub params: Vec<String>,
    pub time: String,
    pub outputs: Vec<String>,
    pub domain: DomainFile,
    pub workspace: Option<WorkspaceFile>,
    pub networks: Vec<NetworkFile>,
    #[serde(default, skip_serializing_if = "serde_json::Value::is_null")]
    pub training: serde_json::Value,
    #[serde(
        default,
        skip_serializing_if = "serde_json::Value::is_null",
        deserialize_with = "super::bounded_json::bounded_value"
    )]
    pub meta: serde_json::Value,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DomainFile {
    pub feature_box: Vec<Interval>,
    pub training_box: Vec<Interval>,
    pub time: Interval,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WorkspaceFile {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

/// One network as the model file writes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NetworkFile {
    pub outputs: Vec<usize>,
    pub hidden: Vec<HiddenFile>,
    pub output: LinearFile,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HiddenFile {
    pub units: UnitCounts,
    pub weights: Vec<Vec<f64>>,
    pub bias: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LinearFile {
    pub weights: Vec<Vec<f64>>,
    pub bias: Vec<f64>,
}

/// The network a (validated) network record describes; `inputs` counts parameters and time.
pub(crate) fn network_from_file(net: &NetworkFile, inputs: usize) -> Network {
    let arch = crate::network::Architecture {
        inputs,
        hidden: net.hidden.iter().map(|h| h.units).collect(),
        outputs: net.outputs.len(),
    };
    let mut params = Vec::with_capacity(arch.parameter_count());
    for layer in &net.hidden {
        params.extend(layer.weights.iter().flatten());
        params.extend(&layer.bias);
    }
    params.extend(net.output.weights.iter().flatten());
    params.extend(&net.output.bias);
    match Network::from_params(arch, params) {
        Some(n) => n,
        None => unreachable!("validated model has consistent parameter counts"),
    }
}

/// The record of one network producing the model outputs `outputs`.
pub(crate) fn network_to_file(outputs: &[usize], net: &Network) -> NetworkFile {
    let layer = |l: usize| {
        let s = net.shapes()[l];
        (
            (0..s.rows).map(|r| net.weight_row(l, r).to_vec()).collect(),
            net.bias(l).to_vec(),
        )
    };
    let hidden = net
        .architecture()
        .hidden
        .iter()
        .enumerate()
        .map(|(l, units)| {
            let (weights, bias) = layer(l);
            HiddenFile {
                units: *units,
                weights,
                bias,
            }
        })
        .collect();
    let (weights, bias) = layer(net.architecture().hidden.len());
    NetworkFile {
        outputs: outputs.to_vec(),
        hidden,
        output: LinearFile { weights, bias },
    }
}
