//! What a user changes of a preset's configuration: a JSON object merged over it key by key,
//! then single values. One path for the CLI's `--config FILE` and flags, and for the Python
//! package's keyword arguments, so that both give the same configuration.

use crate::error::Result;
use crate::json_patch::json_patched;
use crate::search::SearchConfig;
use crate::train::{Schedule, TrainConfig};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Changes to a preset's configuration, applied in the order of the fields: the JSON patch
/// first, then each value given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// A JSON object whose keys override the configuration's (nested objects recursively).
    pub patch: Option<String>,
    /// Total epochs.
    pub epochs: Option<usize>,
    /// Mini-batch size (the trainer's penalty samples follow it).
    pub batch_size: Option<usize>,
    /// Seed of all training randomness.
    pub seed: Option<u64>,
    /// Independent starts (the search: per unit set, shape and L1 weight).
    pub restarts: Option<usize>,
    /// Adam learning rate.
    pub learning_rate: Option<f64>,
    /// L1 weight in phase 2 (the search: the only one it tries).
    pub l1: Option<f64>,
}

impl Overrides {
    /// The trainer's configuration with these changes.
    pub fn train(&self, config: TrainConfig) -> Result<TrainConfig> {
        let mut config = self.patched(config)?;
        self.apply_shared(&mut config.schedule, &mut config.seed);
        if let Some(v) = self.batch_size {
            config.penalty_samples = v;
        }
        if let Some(v) = self.restarts {
            config.restarts = v;
        }
        if let Some(v) = self.l1 {
            config.l1 = v;
        }
        Ok(config)
    }

    /// The search's configuration with these changes, checked.
    pub fn search(&self, config: SearchConfig) -> Result<SearchConfig> {
        let mut config = self.patched(config)?;
        self.apply_shared(&mut config.schedule, &mut config.seed);
        if let Some(v) = self.restarts {
            config.space = config.space.with_starts(v);
        }
        if let Some(v) = self.l1 {
            config.space.l1 = vec![v];
        }
        config.check()
    }

    fn patched<T: Serialize + DeserializeOwned>(&self, config: T) -> Result<T> {
        match &self.patch {
            None => Ok(config),
            Some(text) => json_patched(config, text),
        }
    }

    /// The values both configurations share: the schedule's epochs, batch and learning rate,
    /// and the seed.
    fn apply_shared(&self, schedule: &mut Schedule, seed: &mut u64) {
        if let Some(v) = self.epochs {
            schedule.epochs = v;
        }
        if let Some(v) = self.batch_size {
            schedule.batch_size = v;
        }
        if let Some(v) = self.learning_rate {
            schedule.learning_rate = v;
        }
        if let Some(v) = self.seed {
            *seed = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_patch_comes_first_and_the_values_after_it() {
        let o = Overrides {
            patch: Some(r#"{"epochs": 7, "seed": 9}"#.into()),
            epochs: Some(11),
            ..Overrides::default()
        };
        let c = o.search(SearchConfig::standard()).unwrap();
        assert_eq!((c.schedule.epochs, c.seed), (11, 9));
        let o = Overrides {
            batch_size: Some(40),
            l1: Some(0.5),
            ..Overrides::default()
        };
        let base = TrainConfig::paper(&crate::data::NetworkPreset::for_demonstrations(None, None));
        let c = o.train(base).unwrap();
        assert_eq!(
            (c.schedule.batch_size, c.penalty_samples, c.l1),
            (40, 40, 0.5)
        );
    }

    #[test]
    fn a_bad_patch_names_the_key() {
        let e = json_patched(SearchConfig::standard(), r#"{"epochs": "x"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at epochs: invalid type"), "{e}");
        for (patch, place) in [
            (r#"{"init": {"weight_gain": "x"}}"#, "at init.weight_gain: "),
            (r#"{"epoch": 3}"#, "at epoch: unknown field"),
            (r#"{"space": {"starts": -1}}"#, "at space.starts: "),
        ] {
            let e = json_patched(SearchConfig::standard(), patch)
                .unwrap_err()
                .to_string();
            assert!(e.contains(place), "{patch}: {e}");
            let base =
                TrainConfig::paper(&crate::data::NetworkPreset::for_demonstrations(None, None));
            if !patch.contains("space") {
                let e = json_patched(base, patch).unwrap_err().to_string();
                assert!(e.contains(place), "{patch}: {e}");
            }
        }
        let e = json_patched(SearchConfig::standard(), "[1]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected a JSON object"), "{e}");
    }
}
