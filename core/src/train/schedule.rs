//! The optimisation schedule one network is trained with: Adam's epochs, mini-batch and
//! learning rate with its decay, the three phases of §3.4, magnitude pruning and the
//! initialisation. The trainer ([`super::TrainConfig`]) and every candidate of the search
//! ([`crate::search::SearchConfig`]) carry one, so that both read it, check it and describe it
//! the same way.
//!
//! In JSON the schedule's keys sit beside the configuration's own (`{"epochs": 400, "l1":
//! …}`): a configuration file and a model file's `training.config` read the same whether a
//! key belongs to the schedule or not.

use serde::{Deserialize, Serialize};

use crate::data::NetworkPreset;
use crate::error::{Error, Result};

/// The paper's learning rate for Adam, §3.3.
pub const PAPER_LEARNING_RATE: f64 = 4e-3;
/// Most epochs a configuration may ask for: 100 times the paper's 20 000 (§4, Table 2).
pub const MAX_EPOCHS: usize = 2_000_000;

/// The paper's pruning threshold `delta_W`, §3.4.
pub const PAPER_PRUNE_THRESHOLD: f64 = 0.01;
/// The paper's phase boundaries as fractions of `E`, §3.4 (phase 2 is `[E/4, 3E/4)`).
pub const PAPER_PHASE_ENDS: [f64; 2] = [0.25, 0.75];

/// Default preset: the learning rate ends phase 3 at this fraction of its start.
pub const DEFAULT_FINAL_LR_FRACTION: f64 = 0.05;
/// Initialisation of both presets (the paper gives none): weights `N(0, 0.25 / fan_in)`, zero
/// biases. Smaller than unit gain finds the generating structure of the toy task more often.
pub const DEFAULT_INIT: InitConfig = InitConfig {
    weight_gain: 0.5,
    bias_std: 0.0,
};

/// How initial weights and biases are drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitConfig {
    /// Weights are normal with standard deviation `weight_gain / sqrt(fan_in)`.
    pub weight_gain: f64,
    /// Biases are normal with this standard deviation.
    pub bias_std: f64,
}

/// How one network is optimised (§3.3–3.4).
///
/// The field order is the order of the keys in the search's shard fingerprint; it is part of
/// the shard format.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    /// Total epochs `E`.
    pub epochs: usize,
    /// Mini-batch size.
    pub batch_size: usize,
    /// Adam learning rate at the start.
    pub learning_rate: f64,
    /// Learning rate at the last epoch as a fraction of `learning_rate`; the rate falls
    /// geometrically over phase 3 (1.0: constant, as in the paper).
    pub final_lr_fraction: f64,
    /// End of phase 1 and of phase 2 as fractions of `epochs`.
    pub phase_ends: [f64; 2],
    /// Magnitude pruning threshold `delta_W` of phase 3.
    pub prune_threshold: f64,
    /// Initial weight distribution.
    pub init: InitConfig,
}

impl Schedule {
    /// The paper's schedule for a network preset's epochs and batch (§3.3–3.4): a constant
    /// learning rate of 4e-3, phases at E/4 and 3E/4, pruning below 0.01, and eqln's
    /// initialisation (the paper gives none; docs/training.md).
    pub fn paper(net: &NetworkPreset) -> Schedule {
        Schedule {
            epochs: net.epochs,
            batch_size: net.batch_size,
            learning_rate: PAPER_LEARNING_RATE,
            final_lr_fraction: 1.0,
            phase_ends: PAPER_PHASE_ENDS,
            prune_threshold: PAPER_PRUNE_THRESHOLD,
            init: DEFAULT_INIT,
        }
    }

    /// Checks every value, naming the first bad key as a configuration file spells it.
    pub fn check(&self) -> Result<()> {
        let bad = |field, reason: String| Err(Error::InvalidConfig { field, reason });
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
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
        let [a, b] = self.phase_ends;
        if !(0.0..=1.0).contains(&a) || !(a..=1.0).contains(&b) {
            return bad(
                "phase_ends",
                format!("[{a}, {b}] must satisfy 0 <= a <= b <= 1"),
            );
        }
        Ok(())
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
    use crate::data::BuiltinTask;

    #[test]
    fn paper_phases_follow_section_3_4() {
        let mut s = Schedule::paper(&BuiltinTask::Phi1.network_preset());
        assert_eq!(s.epochs, 20_000);
        assert_eq!(s.phase(4_999), 1);
        assert_eq!(s.phase(5_000), 2);
        assert_eq!(s.phase(14_999), 2);
        assert_eq!(s.phase(15_000), 3);
        assert_eq!(s.learning_rate_at(19_999), PAPER_LEARNING_RATE);
        s.final_lr_fraction = 0.05;
        assert!((s.learning_rate_at(19_999) - 0.05 * PAPER_LEARNING_RATE).abs() < 1e-15);
        assert_eq!(s.learning_rate_at(15_000), PAPER_LEARNING_RATE);
    }

    #[test]
    fn the_keys_sit_beside_the_configurations_own() {
        let c = crate::train::TrainConfig::paper_for_task(BuiltinTask::Toy);
        let v = serde_json::to_value(&c).unwrap();
        assert!(
            v.get("epochs").is_some() && v.get("schedule").is_none(),
            "{v}"
        );
        let back: crate::train::TrainConfig = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(back, c);
        let mut unknown = v;
        unknown["epoch"] = 3.into();
        let e = serde_json::from_value::<crate::train::TrainConfig>(unknown).unwrap_err();
        assert!(e.to_string().contains("unknown field `epoch`"), "{e}");
    }
}
