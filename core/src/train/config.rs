//! Training configuration: the paper's values (§3.3–3.4, Table 2) and eqln's `default` preset.

use serde::{Deserialize, Serialize};

use crate::data::{BuiltinTask, NetworkPreset};
use crate::error::{Error, Result};
use crate::model::{MAX_LAYERS, MAX_LAYER_WIDTH};
use crate::units::UnitCounts;

/// The paper's learning rate for Adam, §3.3.
pub const PAPER_LEARNING_RATE: f64 = 4e-3;
/// The paper's L1 weight `lambda_{W,b}` on the summed |W| + |b|, §3.3.
pub const PAPER_L1: f64 = 4e-3;
/// The paper's penalty weight `lambda_P`, §3.3.
pub const PAPER_PENALTY: f64 = 1e-6;
/// Most epochs a configuration may ask for: 100 times the paper's 20 000 (§4, Table 2).
pub const MAX_EPOCHS: usize = 2_000_000;

/// The paper's penalty period `k` in epochs, §3.3.
pub const PAPER_PENALTY_EVERY: usize = 50;
/// The paper's pruning threshold `delta_W`, §3.4.
pub const PAPER_PRUNE_THRESHOLD: f64 = 0.01;
/// The paper's phase boundaries as fractions of `E`, §3.4 (phase 2 is `[E/4, 3E/4)`).
pub const PAPER_PHASE_ENDS: [f64; 2] = [0.25, 0.75];

/// Default preset: L1 weight, 100× below the paper's (docs/training.md, "L1 weight").
pub const DEFAULT_L1: f64 = PAPER_L1 / 100.0;
/// Default preset: the learning rate ends phase 3 at this fraction of its start.
pub const DEFAULT_FINAL_LR_FRACTION: f64 = 0.05;
/// Default preset: independent starts.
pub const DEFAULT_RESTARTS: usize = 8;
/// Default preset: every 10th time step of each training demonstration is held out for selection.
pub const DEFAULT_HOLDOUT_EVERY: usize = 10;
/// Initialisation of both presets (the paper gives none): weights `N(0, 0.25 / fan_in)`, zero
/// biases. Smaller than unit gain finds the generating structure of the toy task more often.
pub const DEFAULT_INIT: InitConfig = InitConfig {
    weight_gain: 0.5,
    bias_std: 0.0,
};

/// Most starts one training run accepts (each keeps its network until selection).
pub const MAX_RESTARTS: usize = 4096;

/// Named presets selectable on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The paper's numbers verbatim, one start.
    Paper,
    /// eqln's structure search (`docs/training.md`); as a [`TrainConfig`], the
    /// single-architecture trainer with eqln's schedule.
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

/// How initial weights and biases are drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitConfig {
    /// Weights are normal with standard deviation `weight_gain / sqrt(fan_in)`.
    pub weight_gain: f64,
    /// Biases are normal with this standard deviation.
    pub bias_std: f64,
}

/// Everything that determines a training run (with the data, it determines the result exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Hidden layers of every network.
    pub hidden: Vec<UnitCounts>,
    /// Total epochs `E`.
    pub epochs: usize,
    /// Mini-batch size.
    pub batch_size: usize,
    /// Adam learning rate at the start.
    pub learning_rate: f64,
    /// Learning rate at the last epoch as a fraction of `learning_rate`; the rate falls
    /// geometrically over phase 3 (1.0: constant, as in the paper).
    pub final_lr_fraction: f64,
    /// L1 weight `lambda_{W,b}` on the summed |W| + |b|, applied in phase 2.
    pub l1: f64,
    /// Penalty weight `lambda_P`.
    pub penalty: f64,
    /// The penalty term enters every `penalty_every`-th epoch (`k`).
    pub penalty_every: usize,
    /// Unlabeled penalty inputs drawn afresh for every step of a penalty epoch (`N`).
    pub penalty_samples: usize,
    /// Magnitude pruning threshold `delta_W` of phase 3.
    pub prune_threshold: f64,
    /// End of phase 1 and of phase 2 as fractions of `epochs`.
    pub phase_ends: [f64; 2],
    /// Initial weight distribution.
    pub init: InitConfig,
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
            epochs: net.epochs,
            batch_size: net.batch_size,
            learning_rate: PAPER_LEARNING_RATE,
            final_lr_fraction: 1.0,
            l1: PAPER_L1,
            penalty: PAPER_PENALTY,
            penalty_every: PAPER_PENALTY_EVERY,
            penalty_samples: net.batch_size,
            prune_threshold: PAPER_PRUNE_THRESHOLD,
            phase_ends: PAPER_PHASE_ENDS,
            // The paper gives no initialisation; both presets share ours (docs/training.md).
            init: DEFAULT_INIT,
            seed: 0,
            restarts: 1,
            holdout_every: 0,
        }
    }

    /// eqln's default: the paper's schedule and network with the changes `docs/training.md`
    /// justifies by measurement — L1 100× weaker, the learning rate falling 20× over phase 3,
    /// and [`DEFAULT_RESTARTS`] starts selected on held-out training-domain samples.
    pub fn default_for(net: &NetworkPreset) -> TrainConfig {
        TrainConfig {
            l1: DEFAULT_L1,
            final_lr_fraction: DEFAULT_FINAL_LR_FRACTION,
            restarts: DEFAULT_RESTARTS,
            holdout_every: DEFAULT_HOLDOUT_EVERY,
            ..TrainConfig::paper(net)
        }
    }

    /// A preset's configuration for a network and schedule.
    pub fn preset(preset: Preset, net: &NetworkPreset) -> TrainConfig {
        match preset {
            Preset::Paper => TrainConfig::paper(net),
            Preset::Default => TrainConfig::default_for(net),
        }
    }

    /// A preset's single-architecture configuration for a built-in task (network and
    /// schedule from Table 2). For `Preset::Default` this is the trainer with eqln's schedule
    /// on the paper's network, which `eqln reproduce` uses for its ablation, the network
    /// without γ and the MLP; the `default` preset itself is the structure search
    /// ([`crate::search::SearchConfig::standard`]).
    pub fn for_task(preset: Preset, task: BuiltinTask) -> TrainConfig {
        TrainConfig::preset(preset, &task.network_preset())
    }

    /// Checks every value, returning the configuration unchanged when all are usable.
    pub fn check(self) -> Result<TrainConfig> {
        let bad = |field, reason: String| Err(Error::InvalidConfig { field, reason });
        let positive = |v: f64| v.is_finite() && v > 0.0;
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
        if self.epochs == 0 || self.epochs > MAX_EPOCHS {
            return bad(
                "epochs",
                format!("{} must be 1 to {MAX_EPOCHS}", self.epochs),
            );
        }
        if self.batch_size == 0 {
            return bad("batch_size", "must be at least 1".into());
        }
        if !positive(self.learning_rate) {
            return bad(
                "learning_rate",
                format!("{} is not positive", self.learning_rate),
            );
        }
        if !positive(self.final_lr_fraction) || self.final_lr_fraction > 1.0 {
            return bad(
                "final_lr_fraction",
                format!("{} is not in (0, 1]", self.final_lr_fraction),
            );
        }
        for (field, v) in [
            ("l1", self.l1),
            ("penalty", self.penalty),
            ("prune_threshold", self.prune_threshold),
            ("init.bias_std", self.init.bias_std),
        ] {
            if !non_negative(v) {
                return bad(field, format!("{v} is not a non-negative number"));
            }
        }
        if !positive(self.init.weight_gain) {
            return bad(
                "init.weight_gain",
                format!("{} is not positive", self.init.weight_gain),
            );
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
        let [a, b] = self.phase_ends;
        if !(0.0..=1.0).contains(&a) || !(a..=1.0).contains(&b) {
            return bad(
                "phase_ends",
                format!("[{a}, {b}] must satisfy 0 <= a <= b <= 1"),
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

    /// Phase (1, 2 or 3) of a 0-based epoch.
    pub fn phase(&self, epoch: usize) -> u8 {
        let [a, b] = self.phase_bounds();
        if epoch < a {
            1
        } else if epoch < b {
            2
        } else {
            3
        }
    }

    /// First epoch of phase 2 and of phase 3.
    pub fn phase_bounds(&self) -> [usize; 2] {
        let e = self.epochs as f64;
        [
            (self.phase_ends[0] * e).round() as usize,
            (self.phase_ends[1] * e).round() as usize,
        ]
    }

    /// Learning rate in a 0-based epoch: constant through phases 1–2, then falling
    /// geometrically to `final_lr_fraction` of the start by the last epoch.
    pub fn learning_rate_at(&self, epoch: usize) -> f64 {
        let start = self.phase_bounds()[1];
        if epoch < start || self.final_lr_fraction >= 1.0 || self.epochs <= start + 1 {
            return self.learning_rate;
        }
        let f = (epoch - start) as f64 / (self.epochs - 1 - start) as f64;
        self.learning_rate * self.final_lr_fraction.powf(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_phases_follow_section_3_4() {
        let c = TrainConfig::for_task(Preset::Paper, BuiltinTask::Phi1);
        assert_eq!(c.epochs, 20_000);
        assert_eq!(c.phase(4_999), 1);
        assert_eq!(c.phase(5_000), 2);
        assert_eq!(c.phase(14_999), 2);
        assert_eq!(c.phase(15_000), 3);
        assert_eq!(c.learning_rate_at(19_999), PAPER_LEARNING_RATE);
        let d = TrainConfig::for_task(Preset::Default, BuiltinTask::Phi1);
        assert!((d.learning_rate_at(19_999) - 0.05 * PAPER_LEARNING_RATE).abs() < 1e-15);
        assert_eq!(d.learning_rate_at(15_000), PAPER_LEARNING_RATE);
    }

    #[test]
    fn check_refuses_bad_values() {
        let good = TrainConfig::for_task(Preset::Paper, BuiltinTask::Toy);
        assert!(good.clone().check().is_ok());
        let cases: Vec<(&str, TrainConfig)> = vec![
            (
                "epochs",
                TrainConfig {
                    epochs: 0,
                    ..good.clone()
                },
            ),
            (
                "learning_rate",
                TrainConfig {
                    learning_rate: f64::NAN,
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
                    phase_ends: [0.8, 0.5],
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
