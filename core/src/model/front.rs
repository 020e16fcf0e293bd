//! The Pareto front a searched model carries (`training.search`, docs/model-format.md): per
//! network, the candidates that are not dominated in complexity and validation error, with
//! their networks, so that another equation than the picked one can be used (`--pick`).
//!
//! It lives under `training`, which version-1 readers ignore, so the format version stays 1.
//! eqln itself validates it on load like the top-level networks.

use serde::{Deserialize, Serialize};

use super::validate::network_shapes;
use super::wire::{network_from_file, NetworkFile};
use super::{Model, SubNetwork};
use crate::error::{Error, Result};

/// The values of [`SearchRecord::selection`].
pub const SELECTIONS: [&str; 3] = ["edge", "vertices", "time-steps"];

/// The `training.search` record of a model trained by the `default` search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchRecord {
    /// Which score selected: `"edge"` (held-out edge demonstrations), `"vertices"` (no edge
    /// split: the hull vertices held out one at a time) or `"time-steps"`.
    pub selection: String,
    /// Task parameters of the edge demonstrations that were held out, together or (for
    /// `"vertices"`) one at a time (empty for time steps).
    pub edge: Vec<Vec<f64>>,
    /// The faces of the level check (empty where it does not apply).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub levels: Vec<LevelFace>,
    /// The pick rule, in words.
    pub rule: String,
    /// Per network of the model, in order.
    pub networks: Vec<NetworkFront>,
}

/// One face of the level check: the training demonstrations at an outer level of a task
/// parameter, held out in turn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelFace {
    /// The task parameter (index into the model's `params`).
    pub param: usize,
    /// Its level.
    pub level: f64,
    /// Demonstrations at that level.
    pub demos: usize,
}

/// One network's front.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetworkFront {
    /// Model outputs the network produces.
    pub outputs: Vec<usize>,
    /// Finalists the search compared (the front holds the non-dominated ones).
    pub finalists: usize,
    /// Validation scores up to this count as equal (round-off): `1e-16` times the mean square
    /// of the validation outputs.
    pub floor: f64,
    /// Position of the picked candidate in `front`.
    pub picked: usize,
    /// The non-dominated candidates, simplest first.
    pub front: Vec<FrontEntry>,
}

/// One candidate on a front.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontEntry {
    /// Non-zero parameters.
    pub complexity: usize,
    /// The validation score that ranked it: the edge MSE (or the time-step MSE), or the level
    /// score where that is larger.
    pub score: f64,
    /// MSE on the held-out edge demonstrations, if there were any.
    pub edge_mse: Option<f64>,
    /// The level check's score (worst face MSE after a perturbed refit on the rest), or with
    /// `"vertices"` selection the worst vertex fold's MSE after a refit on the rest; where
    /// either applies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level_mse: Option<f64>,
    /// MSE on the held-out time steps of the inner demonstrations.
    pub steps_mse: f64,
    /// MSE on every training demonstration after the refit.
    pub training_mse: f64,
    /// The family it came from, e.g. `1×{id, sin, cos, mul}×2`.
    pub family: String,
    /// Its L1 weight.
    pub l1: f64,
    /// Its start within the family and L1 weight.
    pub start: usize,
    /// The network, refitted on every training demonstration.
    pub(crate) network: NetworkFile,
}

impl FrontEntry {
    /// The entry's network; `inputs` counts the model's parameters and time.
    pub fn network_for(&self, inputs: usize) -> crate::network::Network {
        network_from_file(&self.network, inputs)
    }

    /// A front entry for `network`, which produces `outputs`, with every error `score`, from
    /// family `family` (for tests of what ranks candidates).
    #[cfg(test)]
    pub(crate) fn scored(
        outputs: &[usize],
        network: &crate::network::Network,
        score: f64,
        family: &str,
    ) -> FrontEntry {
        FrontEntry {
            complexity: network.nonzero_count(),
            score,
            edge_mse: None,
            level_mse: None,
            steps_mse: score,
            training_mse: score,
            family: family.into(),
            l1: 0.0,
            start: 0,
            network: super::wire::network_to_file(outputs, network),
        }
    }
}

/// Which front candidate to use per network (`--pick`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Pick {
    /// Candidate `k` (simplest first) of every network.
    All(usize),
    /// Candidate `k` of the network that produces the named output.
    Named(Vec<(String, usize)>),
}

impl Pick {
    /// Parses `K` or `NAME=K,NAME=K` (names are model outputs; a network is named by any
    /// output it produces).
    pub fn parse(text: &str) -> std::result::Result<Pick, String> {
        let text = text.trim();
        if let Ok(k) = text.parse::<usize>() {
            return Ok(Pick::All(k));
        }
        let mut named = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, k) = item.split_once('=').ok_or_else(|| {
                format!("`{}`: expected K or OUTPUT=K", crate::names::shown(item))
            })?;
            let k = k.trim().parse::<usize>().map_err(|_| {
                format!(
                    "`{}`: `{}` is not a front position (0, 1, …)",
                    crate::names::shown(item),
                    crate::names::shown(k.trim())
                )
            })?;
            named.push((name.trim().to_string(), k));
        }
        if named.is_empty() {
            return Err("expected K or OUTPUT=K".into());
        }
        Ok(Pick::Named(named))
    }
}

fn finite(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

impl SearchRecord {
    /// What the front's scores are, for labels: `edge`, `vertex-fold` or `time-steps`.
    pub fn score_name(&self) -> &str {
        match self.selection.as_str() {
            "vertices" => "vertex-fold",
            other => other,
        }
    }

    /// Checks the record against the model it belongs to; failures are `(place, reason)`
    /// relative to `training.search`.
    pub(super) fn check(&self, model: &Model) -> std::result::Result<(), (String, String)> {
        let inputs = model.params.len() + 1;
        if !SELECTIONS.contains(&self.selection.as_str()) {
            return Err((
                "selection".into(),
                format!(
                    "`{}` is not one of {}",
                    crate::names::shown(&self.selection),
                    SELECTIONS.join(", ")
                ),
            ));
        }
        if self.networks.len() != model.networks.len() {
            return Err((
                "networks".into(),
                format!(
                    "{} fronts for {} networks",
                    self.networks.len(),
                    model.networks.len()
                ),
            ));
        }
        for (g, (f, sub)) in self.networks.iter().zip(&model.networks).enumerate() {
            let at = format!("networks[{g}]");
            if f.outputs != sub.outputs {
                return Err((
                    format!("{at}.outputs"),
                    "differ from the outputs of the model's network".into(),
                ));
            }
            if f.front.is_empty() || f.picked >= f.front.len() {
                return Err((
                    format!("{at}.picked"),
                    format!(
                        "{} is not a position of the {}-entry front",
                        f.picked,
                        f.front.len()
                    ),
                ));
            }
            for (k, e) in f.front.iter().enumerate() {
                e.check(&format!("{at}.front[{k}]"), &f.outputs, inputs)?;
            }
        }
        Ok(())
    }
}

impl FrontEntry {
    /// Checks the entry of a network producing `outputs` from `inputs` inputs; failures are
    /// `(place, reason)` with `place` under `at`.
    pub(crate) fn check(
        &self,
        at: &str,
        outputs: &[usize],
        inputs: usize,
    ) -> std::result::Result<(), (String, String)> {
        if self.network.outputs != outputs {
            return Err((
                format!("{at}.network.outputs"),
                "differ from the front's outputs".into(),
            ));
        }
        network_shapes(&format!("{at}.network"), &self.network, inputs)?;
        let numbers = [self.score, self.steps_mse, self.training_mse, self.l1];
        if !numbers.iter().all(|&v| finite(v)) || !self.edge_mse.is_none_or(finite) {
            return Err((at.into(), "scores must be finite and non-negative".into()));
        }
        Ok(())
    }
}

impl Model {
    /// The one-network model of front candidate `entry` of `network`: its outputs, named as in
    /// this model, and nothing else.
    pub fn candidate(&self, network: &NetworkFront, entry: &FrontEntry) -> Model {
        let outputs: Vec<String> = network
            .outputs
            .iter()
            .map(|&o| self.outputs[o].clone())
            .collect();
        Model {
            networks: vec![SubNetwork {
                outputs: (0..outputs.len()).collect(),
                network: entry.network_for(self.params.len() + 1),
            }],
            outputs,
            ..self.clone()
        }
    }

    /// The search record of a model trained by the `default` search, if it has one.
    pub fn search_record(&self) -> Option<SearchRecord> {
        let v = self.training.get("search")?;
        serde_json::from_value(v.clone()).ok()
    }

    /// The model with other front candidates in place of the picked ones.
    pub fn with_pick(&self, pick: &Pick) -> Result<Model> {
        let bad = |reason: String| Error::InvalidConfig {
            field: "pick",
            reason,
        };
        let Some(mut record) = self.search_record() else {
            return Err(bad(
                "the model has no Pareto front (it was not trained by the default search)".into(),
            ));
        };
        let inputs = self.params.len() + 1;
        let mut choice: Vec<Option<usize>> = vec![None; record.networks.len()];
        match pick {
            Pick::All(k) => choice.iter_mut().for_each(|c| *c = Some(*k)),
            Pick::Named(list) => {
                for (name, k) in list {
                    let Some(o) = self.outputs.iter().position(|n| n == name) else {
                        return Err(bad(format!(
                            "`{}` is not an output (outputs: {})",
                            crate::names::shown(name),
                            self.outputs.join(", ")
                        )));
                    };
                    let g = record
                        .networks
                        .iter()
                        .position(|f| f.outputs.contains(&o))
                        .unwrap_or(0);
                    choice[g] = Some(*k);
                }
            }
        }
        let mut model = self.clone();
        for (g, k) in choice.iter().enumerate() {
            let Some(k) = *k else { continue };
            let f = &mut record.networks[g];
            let Some(entry) = f.front.get(k) else {
                let first = self.outputs[f.outputs[0]].as_str();
                return Err(bad(format!(
                    "the front of the network for `{first}` has {} candidates (0 to {})",
                    f.front.len(),
                    f.front.len() - 1
                )));
            };
            model.networks[g] = SubNetwork {
                outputs: f.outputs.clone(),
                network: network_from_file(&entry.network, inputs),
            };
            f.picked = k;
        }
        if let Some(obj) = model.training.as_object_mut() {
            obj.insert(
                "search".into(),
                serde_json::to_value(&record).unwrap_or_default(),
            );
        }
        Ok(model)
    }
}
