//! `eqln-core`: the Task-Parameterized Equation Learner Network (Villeda, Piater, Saveriano,
//! RAS 2022) — its units and network, the three-phase trainer, the paper's tasks and CSV
//! demonstrations, and the versioned model file.
//!
//! ```
//! use eqln_core::data::BuiltinTask;
//! use eqln_core::train::{train, Preset, TrainConfig};
//!
//! let task = BuiltinTask::Toy.task();
//! let mut config = TrainConfig::for_task(Preset::Default, BuiltinTask::Toy);
//! config.epochs = 20; // a real run uses the preset's schedule
//! config.restarts = 2;
//! let report = train(&task, &config, &[], &|_| {}).unwrap();
//! let y = report.model.predict(&[1.0], 2.5);
//! assert_eq!(y.len(), 1);
//! ```

#![deny(missing_docs)]

pub mod atomic_file;
pub mod data;
pub mod domain;
mod error;
pub mod evaluate;
pub mod expr;
pub mod input_file;
pub mod json_patch;
pub mod model;
pub mod names;
pub mod network;
pub mod overrides;
pub mod search;
pub mod syntax;
pub mod train;
pub mod units;

pub use error::{Error, Result};
