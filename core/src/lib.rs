//! `eqln-core`: the Task-Parameterized Equation Learner Network (Villeda, Piater, Saveriano,
//! RAS 2022) — its units and network, the three-phase trainer, the paper's tasks and CSV
//! demonstrations, and the versioned model file.
//!
//! The `default` preset is a structure search over unit sets, depths and L1 weights
//! ([`search`], docs/training.md); `eqln train` runs it on a task or a CSV of demonstrations:
//!
//! ```
//! use eqln_core::data::BuiltinTask;
//! use eqln_core::search::{search, Observer, SearchConfig};
//!
//! let task = BuiltinTask::Toy.task();
//! // `eqln demo`'s search; `SearchConfig::standard()` is the `default` preset's.
//! let mut config = SearchConfig::demo();
//! config.schedule.epochs = 100; // a real run keeps the preset's schedule
//! config.space.starts = 1;
//! config.polish_iterations = vec![20, 50];
//! let model = search(&task, &config, &[], &Observer::quiet()).unwrap();
//! let y = model.predict(&[1.0], 2.5);
//! assert_eq!(y.len(), 1);
//! ```
//!
//! The paper's trainer on one architecture is [`train::train`] with
//! [`train::TrainConfig::paper`].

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
