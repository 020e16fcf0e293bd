//! The model file, format version 1 (SPEC §2): JSON, read with validation, written atomically.

use std::path::Path;

use serde::Deserialize;

use super::front::SearchRecord;
use super::wire::{network_from_file, network_to_file, DomainFile, ModelFile, WorkspaceFile};
use super::{validate, Model, SubNetwork};
use crate::atomic_file::write_atomically;
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};

/// Value of the `"format"` key.
pub const FORMAT_NAME: &str = "eqln-model";
/// The format version this build reads and writes.
pub const FORMAT_VERSION: u64 = 1;
/// Largest model file accepted, in bytes (a 1x three-layer model is a few kB).
pub const MAX_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Just enough of a file to report a wrong format or version before anything else.
#[derive(Deserialize)]
struct Probe {
    format: Option<serde_json::Value>,
    version: Option<serde_json::Value>,
}

impl Model {
    /// Reads and validates a model file.
    pub fn load(path: &Path) -> Result<Model> {
        let text = crate::input_file::read_capped(path, MAX_FILE_BYTES)?;
        Model::from_json(&text, path)
    }

    /// Parses and validates a model from JSON text; `origin` names it in errors.
    pub fn from_json(text: &str, origin: &Path) -> Result<Model> {
        let syntax = |e: &serde_json::Error, reason: String| Error::ModelSyntax {
            path: origin.to_path_buf(),
            line: e.line(),
            column: e.column(),
            reason,
        };
        if let Ok(probe) = serde_json::from_str::<Probe>(text) {
            let invalid = |place: &str, reason: String| Error::InvalidModel {
                path: origin.to_path_buf(),
                place: place.into(),
                reason,
            };
            match probe.format {
                Some(serde_json::Value::String(f)) if f == FORMAT_NAME => {}
                Some(other) => {
                    return Err(invalid(
                        "format",
                        format!("expected \"{FORMAT_NAME}\", found {other}"),
                    ))
                }
                None => {
                    return Err(invalid(
                        "format",
                        format!("missing; an eqln model has \"format\": \"{FORMAT_NAME}\""),
                    ))
                }
            }
            match probe.version {
                Some(v) if v.as_u64() == Some(FORMAT_VERSION) => {}
                Some(v) => {
                    return Err(invalid(
                        "version",
                        format!(
                        "version {v} is not supported; this build reads version {FORMAT_VERSION}"
                    ),
                    ))
                }
                None => return Err(invalid("version", "missing".into())),
            }
        }
        let mut de = serde_json::Deserializer::from_str(text);
        let file: ModelFile = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let place = e.path().to_string();
            let inner = e.into_inner();
            let what = strip_position(&inner.to_string());
            let reason = if place == "." {
                what
            } else {
                format!("at {place}: {what}")
            };
            syntax(&inner, reason)
        })?;
        de.end()
            .map_err(|e| syntax(&e, "trailing characters after the model".into()))?;
        validate::model_file(&file).map_err(|(place, reason)| Error::InvalidModel {
            path: origin.to_path_buf(),
            place,
            reason,
        })?;
        let model = from_file(file);
        if let Some(v) = model.training.get("search") {
            let invalid = |place: String, reason: String| Error::InvalidModel {
                path: origin.to_path_buf(),
                place: format!("training.search{place}"),
                reason,
            };
            let record: SearchRecord =
                serde_path_to_error::deserialize(v.clone()).map_err(|e| {
                    let place = e.path().to_string();
                    let place = if place == "." {
                        String::new()
                    } else {
                        format!(".{place}")
                    };
                    invalid(place, e.into_inner().to_string())
                })?;
            record
                .check(&model)
                .map_err(|(place, reason)| invalid(format!(".{place}"), reason))?;
        }
        Ok(model)
    }

    /// The model as pretty-printed JSON text (numbers in shortest round-trip form).
    pub fn to_json(&self) -> String {
        let file = to_file(self);
        // Serialising plain structs of finite numbers and strings cannot fail.
        serde_json::to_string_pretty(&file).unwrap_or_default() + "\n"
    }

    /// Writes the model to `path` atomically (temporary file + rename).
    pub fn save(&self, path: &Path) -> Result<()> {
        let text = self.to_json();
        write_atomically(path, |w| w.write_all(text.as_bytes()))
    }
}

/// serde_json appends " at line L column C"; the error type carries those separately.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

fn from_file(file: ModelFile) -> Model {
    let inputs = file.params.len() + 1;
    let networks = file
        .networks
        .iter()
        .map(|net| SubNetwork {
            outputs: net.outputs.clone(),
            network: network_from_file(net, inputs),
        })
        .collect();
    Model {
        params: file.params,
        time: file.time,
        outputs: file.outputs,
        domain: Domain {
            feature_box: file.domain.feature_box,
            training_box: file.domain.training_box,
            time: file.domain.time,
        },
        workspace: file.workspace.map(|w| Workspace {
            min: w.min,
            max: w.max,
        }),
        networks,
        training: file.training,
        meta: file.meta,
    }
}

fn to_file(model: &Model) -> ModelFile {
    let networks = model
        .networks
        .iter()
        .map(|sub| network_to_file(&sub.outputs, &sub.network))
        .collect();
    ModelFile {
        format: FORMAT_NAME.into(),
        version: FORMAT_VERSION,
        params: model.params.clone(),
        time: model.time.clone(),
        outputs: model.outputs.clone(),
        domain: DomainFile {
            feature_box: model.domain.feature_box.clone(),
            training_box: model.domain.training_box.clone(),
            time: model.domain.time,
        },
        workspace: model.workspace.as_ref().map(|w| WorkspaceFile {
            min: w.min.clone(),
            max: w.max.clone(),
        }),
        networks,
        training: model.training.clone(),
        meta: model.meta.clone(),
    }
}
