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
    let base = serde_json::to_value(&value).map_err(|e| bad(e.to_string()))?;
    let mut merged = base.clone();
    merge_json(&mut merged, patch.clone());
    serde_path_to_error::deserialize::<_, T>(merged).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." {
            // Keys of a flattened part (a configuration's schedule) reach serde without their
            // path: the culprit is the first patch key that fails alone.
            culprit::<T>(&base, &patch, "").unwrap_or(path)
        } else {
            path
        };
        bad(format!("at {path}: {}", e.inner()))
    })
}

/// The dotted path of the first key of `patch` that, merged alone over `base`, makes it fail
/// to read as a `T` (descending into objects); `None` if none fails alone.
fn culprit<T: DeserializeOwned>(
    base: &serde_json::Value,
    patch: &serde_json::Value,
    prefix: &str,
) -> Option<String> {
    let serde_json::Value::Object(keys) = patch else {
        return None;
    };
    for (k, v) in keys {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let mut alone = serde_json::Value::Object(serde_json::Map::new());
        let mut slot = &mut alone;
        for part in path.split('.') {
            slot = &mut slot[part];
        }
        *slot = v.clone();
        let mut merged = base.clone();
        merge_json(&mut merged, alone);
        if serde_json::from_value::<T>(merged).is_err() {
            return culprit::<T>(base, v, &path).or(Some(path));
        }
    }
    None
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
