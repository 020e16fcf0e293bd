//! The subcommands. Each turns its arguments into a plan, runs it through `eqln-core`, and prints.

pub mod dataset;
pub mod demo;
pub mod eval;
pub mod train;

use std::time::Instant;

use anyhow::Result;
use eqln_core::data::Task;
use eqln_core::train::{train, TrainConfig, TrainReport};

use crate::args::ConfigOverrides;
use crate::progress::TrainingBar;

/// Applies command-line overrides to a preset's configuration.
pub fn apply_overrides(mut config: TrainConfig, o: &ConfigOverrides) -> TrainConfig {
    if let Some(v) = o.epochs {
        config.epochs = v;
    }
    if let Some(v) = o.batch_size {
        config.batch_size = v;
        config.penalty_samples = v;
    }
    if let Some(v) = o.seed {
        config.seed = v;
    }
    if let Some(v) = o.restarts {
        config.restarts = v;
    }
    if let Some(v) = o.lr {
        config.learning_rate = v;
    }
    if let Some(v) = o.l1 {
        config.l1 = v;
    }
    config
}

/// Trains with a progress bar and returns the report and the wall time in seconds.
pub fn train_with_bar(
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
    quiet: bool,
) -> Result<(TrainReport, f64)> {
    let networks = groups.len().max(1);
    let bar = TrainingBar::new(networks, config.restarts, config.epochs, quiet);
    let start = Instant::now();
    let report = train(task, config, groups, &|p| bar.update(p));
    bar.finish();
    Ok((report?, start.elapsed().as_secs_f64()))
}
