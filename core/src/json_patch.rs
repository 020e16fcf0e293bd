//! A JSON object merged over a configuration, key by key (`--config FILE`): the one patch
//! helper of every configuration type.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{Error, Result};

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
