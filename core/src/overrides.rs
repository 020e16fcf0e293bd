//! What a user changes of a preset's configuration: a JSON object merged over it key by key,
//! then single values. One path for the CLI's `--config FILE` and flags, and for the Python
//! package's keyword arguments, so that both give the same configuration.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::search::SearchConfig;
use crate::train::TrainConfig;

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
        let mut config = match &self.patch {
            None => config,
            Some(text) => json_patched(config, text)?,
        };
        if let Some(v) = self.epochs {
            config.epochs = v;
        }
        if let Some(v) = self.batch_size {
            config.batch_size = v;
            config.penalty_samples = v;
        }
        if let Some(v) = self.seed {
            config.seed = v;
        }
        if let Some(v) = self.restarts {
            config.restarts = v;
        }
        if let Some(v) = self.learning_rate {
            config.learning_rate = v;
        }
        if let Some(v) = self.l1 {
            config.l1 = v;
        }
        Ok(config)
    }

    /// The search's configuration with these changes, checked.
    pub fn search(&self, config: SearchConfig) -> Result<SearchConfig> {
        let mut config = match &self.patch {
            None => config,
            Some(text) => json_patched(config, text)?,
        };
        if let Some(v) = self.epochs {
            config.epochs = v;
        }
        if let Some(v) = self.batch_size {
            config.batch_size = v;
        }
        if let Some(v) = self.seed {
            config.seed = v;
        }
        if let Some(v) = self.restarts {
            config.space = config.space.with_starts(v);
        }
        if let Some(v) = self.learning_rate {
            config.learning_rate = v;
        }
        if let Some(v) = self.l1 {
            config.space.l1 = vec![v];
        }
        config.check()
    }
}

/// `value` with the keys of the JSON object `text` merged over it, key by key (nested objects
/// recursively); unknown keys and wrong types are refused with the JSON path.
pub fn json_patched<T: Serialize + DeserializeOwned>(value: T, text: &str) -> Result<T> {
    let bad = |reason: String| Error::InvalidConfig {
        field: "config",
        reason,
    };
    let patch: serde_json::Value =
        serde_json::from_str(text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
    if !patch.is_object() {
        return Err(bad("expected a JSON object of configuration keys".into()));
    }
    let mut base = serde_json::to_value(&value).map_err(|e| bad(e.to_string()))?;
    merge_json(&mut base, patch);
    serde_path_to_error::deserialize(base)
        .map_err(|e| bad(format!("at {}: {}", e.path(), e.inner())))
}

/// Recursively overwrites `base` with the keys of `patch`.
pub(crate) fn merge_json(base: &mut serde_json::Value, patch: serde_json::Value) {
    match (base, patch) {
        (serde_json::Value::Object(b), serde_json::Value::Object(p)) => {
            for (k, v) in p {
                match b.get_mut(&k) {
                    Some(slot) if slot.is_object() && v.is_object() => merge_json(slot, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, p) => *b = p,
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
        assert_eq!((c.epochs, c.seed), (11, 9));
        let o = Overrides {
            batch_size: Some(40),
            l1: Some(0.5),
            ..Overrides::default()
        };
        let base = TrainConfig::paper(&crate::data::NetworkPreset::for_demonstrations(None, None));
        let c = o.train(base).unwrap();
        assert_eq!((c.batch_size, c.penalty_samples, c.l1), (40, 40, 0.5));
    }

    #[test]
    fn a_bad_patch_names_the_key() {
        let e = json_patched(SearchConfig::standard(), r#"{"epochs": "x"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at epochs"), "{e}");
        let e = json_patched(SearchConfig::standard(), "[1]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected a JSON object"), "{e}");
    }
}
