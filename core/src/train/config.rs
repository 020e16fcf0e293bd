//! The trainer's configuration: the paper's values (§3.3–3.4, Table 2) and eqln's tuned
//! schedule for one architecture.

use serde::{Deserialize, Serialize};

use crate::data::{BuiltinTask, NetworkPreset};
use crate::error::{Error, Result};
use crate::model::{MAX_LAYERS, MAX_LAYER_WIDTH};
use crate::units::UnitCounts;

use super::schedule::{Schedule, DEFAULT_FINAL_LR_FRACTION};

/// The paper's L1 weight `lambda_{W,b}` on the summed |W| + |b|, §3.3.
pub const PAPER_L1: f64 = 4e-3;
/// The paper's penalty weight `lambda_P`, §3.3.
pub const PAPER_PENALTY: f64 = 1e-6;
/// The paper's penalty period `k` in epochs, §3.3.
pub const PAPER_PENALTY_EVERY: usize = 50;
/// Default preset: L1 weight, 100× below the paper's (docs/training.md, "L1 weight").
pub const DEFAULT_L1: f64 = PAPER_L1 / 100.0;
/// Default preset: independent starts.
pub const DEFAULT_RESTARTS: usize = 8;
/// Default preset: every 10th time step of each training demonstration is held out for selection.
pub const DEFAULT_HOLDOUT_EVERY: usize = 10;
/// Most starts one training run accepts (each keeps its network until selection).
pub const MAX_RESTARTS: usize = 4096;

/// The two presets of the command line (`eqln train --preset`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The paper's trainer with its numbers verbatim, one start ([`TrainConfig::paper`]).
    Paper,
    /// eqln's structure search ([`crate::search::SearchConfig::standard`], docs/training.md).
    Default,
}

impl Preset {
    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Default => "default",
        }
    }
}

/// Everything that determines a run of the trainer on one architecture (with the data, it
/// determines the result exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Hidden layers of every network.
    pub hidden: Vec<UnitCounts>,
    /// Epochs, batch, learning rate, phases, pruning and initialisation.
    #[serde(flatten)]
    pub schedule: Schedule,
    /// L1 weight `lambda_{W,b}` on the summed |W| + |b|, applied in phase 2.
    pub l1: f64,
    /// Penalty weight `lambda_P`.
    pub penalty: f64,
    /// The penalty term enters every `penalty_every`-th epoch (`k`).
    pub penalty_every: usize,
    /// Unlabeled penalty inputs drawn afresh for every step of a penalty epoch (`N`).
    pub penalty_samples: usize,
    /// Seed of everything random in training.
    pub seed: u64,
    /// Independent starts trained in parallel; the best on training-domain data is kept.
    pub restarts: usize,
    /// Hold out every `holdout_every`-th time step of each training demonstration for model
    /// selection (0: none, select on the training fit).
    pub holdout_every: usize,
}

impl TrainConfig {
    /// This configuration with the keys of a JSON object (`--config FILE`) merged over it, key by
    /// key (nested objects recursively); unknown keys and wrong types are refused.
    pub fn with_json_patch(self, text: &str) -> Result<TrainConfig> {
        crate::json_patch::json_patched(self, text)
    }

    /// The paper's numbers verbatim for a network and schedule (§3.3–3.4): constant learning
    /// rate, L1 4e-3, one start, no hold-out.
    pub fn paper(net: &NetworkPreset) -> TrainConfig {
        TrainConfig {
            hidden: net.hidden.clone(),
            schedule: Schedule::paper(net),
            l1: PAPER_L1,
            penalty: PAPER_PENALTY,
            penalty_every: PAPER_PENALTY_EVERY,
            penalty_samples: net.batch_size,
            seed: 0,
            restarts: 1,
            holdout_every: 0,
        }
    }

    /// The paper's trainer for a built-in task (network and schedule from Table 2).
    pub fn paper_for_task(task: BuiltinTask) -> TrainConfig {
        TrainConfig::paper(&task.network_preset())
    }

    /// The paper's trainer and network with the schedule changes `docs/training.md` justifies
    /// by measurement — L1 100× weaker, the learning rate falling 20× over phase 3, and
    /// [`DEFAULT_RESTARTS`] starts selected on held-out training-domain samples. `eqln
    /// reproduce` trains its ablation, the network without γ and the MLP with it; the
    /// `default` preset itself is the structure search
    /// ([`crate::search::SearchConfig::standard`]).
    pub fn tuned(net: &NetworkPreset) -> TrainConfig {
        let paper = TrainConfig::paper(net);
        TrainConfig {
            schedule: Schedule {
                final_lr_fraction: DEFAULT_FINAL_LR_FRACTION,
                ..paper.schedule.clone()
            },
            l1: DEFAULT_L1,
            restarts: DEFAULT_RESTARTS,
            holdout_every: DEFAULT_HOLDOUT_EVERY,
            ..paper
        }
    }

    /// [`TrainConfig::tuned`] for a built-in task (network and schedule from Table 2).
    pub fn tuned_for_task(task: BuiltinTask) -> TrainConfig {
        TrainConfig::tuned(&task.network_preset())
    }

    /// Checks every value, returning the configuration unchanged when all are usable.
    pub fn check(self) -> Result<TrainConfig> {
        let bad = |field, reason: String| Err(Error::InvalidConfig { field, reason });
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if self.hidden.iter().any(|h| h.outputs() == 0) {
            return bad(
                "hidden",
                "every hidden layer needs at least one unit".into(),
            );
        }
        if self.hidden.len() > MAX_LAYERS {
            let n = self.hidden.len();
            return bad(
                "hidden",
                format!("{n} layers exceed the limit of {MAX_LAYERS}"),
            );
        }
        if let Some(h) = self
            .hidden
            .iter()
            .find(|h| h.pre_activations() > MAX_LAYER_WIDTH)
        {
            let w = h.pre_activations();
            return bad(
                "hidden",
                format!("{w} pre-activations exceed the limit of {MAX_LAYER_WIDTH}"),
            );
        }
        if self.restarts > MAX_RESTARTS {
            let r = self.restarts;
            return bad(
                "restarts",
                format!("{r} exceeds the limit of {MAX_RESTARTS}"),
            );
        }
        self.schedule.check()?;
        for (field, v) in [("l1", self.l1), ("penalty", self.penalty)] {
            if !non_negative(v) {
                return bad(field, format!("{v} is not a non-negative number"));
            }
        }
        if self.penalty_every == 0 {
            return bad("penalty_every", "must be at least 1".into());
        }
        if self.penalty > 0.0 && self.penalty_samples == 0 {
            return bad(
                "penalty_samples",
                "must be at least 1 when the penalty is on".into(),
            );
        }
        if self.restarts == 0 {
            return bad("restarts", "must be at least 1".into());
        }
        if self.holdout_every == 1 {
            return bad("holdout_every", "1 would hold out every sample".into());
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_refuses_bad_values() {
        let good = TrainConfig::paper_for_task(BuiltinTask::Toy);
        assert!(good.clone().check().is_ok());
        let cases: Vec<(&str, TrainConfig)> = vec![
            (
                "epochs",
                TrainConfig {
                    schedule: Schedule {
                        epochs: 0,
                        ..good.schedule.clone()
                    },
                    ..good.clone()
                },
            ),
            (
                "learning_rate",
                TrainConfig {
                    schedule: Schedule {
                        learning_rate: f64::NAN,
                        ..good.schedule.clone()
                    },
                    ..good.clone()
                },
            ),
            (
                "l1",
                TrainConfig {
                    l1: -1.0,
                    ..good.clone()
                },
            ),
            (
                "restarts",
                TrainConfig {
                    restarts: 0,
                    ..good.clone()
                },
            ),
            (
                "phase_ends",
                TrainConfig {
                    schedule: Schedule {
                        phase_ends: [0.8, 0.5],
                        ..good.schedule.clone()
                    },
                    ..good.clone()
                },
            ),
            (
                "restarts",
                TrainConfig {
                    restarts: MAX_RESTARTS + 1,
                    ..good.clone()
                },
            ),
            (
                "hidden",
                TrainConfig {
                    hidden: vec![crate::units::UnitCounts::uniform(1000)],
                    ..good.clone()
                },
            ),
        ];
        for (field, cfg) in cases {
            match cfg.check() {
                Err(Error::InvalidConfig { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: expected InvalidConfig, got {other:?}"),
            }
        }
    }
}
