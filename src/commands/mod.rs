//! The subcommands. Each turns its arguments into a plan, runs it through `eqln-core`, and prints.

pub mod dataset;
pub mod demo;
pub mod eval;
pub mod reproduce;
pub mod select;
pub mod show;
pub mod train;

use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Result;
use eqln_core::data::Task;
use eqln_core::input_file::read_capped;
use eqln_core::model::Model;
use eqln_core::overrides::Overrides;
use eqln_core::search::SearchConfig;
use eqln_core::train::{train_with_checkpoint, TrainConfig, TrainReport};
use indicatif::MultiProgress;

/// Largest `--config FILE` read.
const MAX_CONFIG_BYTES: u64 = 16 * 1024 * 1024;

use crate::args::ConfigOverrides;
use crate::progress::TrainingBar;

/// The command line's changes to a preset's configuration: first `--config FILE`, merged key
/// by key, then the individual flags.
fn overrides(o: &ConfigOverrides) -> Result<Overrides> {
    Ok(Overrides {
        patch: o
            .config
            .as_deref()
            .map(|path| read_capped(path, MAX_CONFIG_BYTES))
            .transpose()?,
        epochs: o.epochs,
        batch_size: o.batch_size,
        seed: o.seed,
        restarts: o.restarts,
        learning_rate: o.lr,
        l1: o.l1,
    })
}

/// A refused configuration, naming `--config FILE` when the file's keys are what is wrong.
fn refused(e: eqln_core::Error, o: &ConfigOverrides, what: &str) -> anyhow::Error {
    match (&e, &o.config) {
        (
            eqln_core::Error::InvalidConfig {
                field: "config", ..
            },
            Some(path),
        ) => anyhow::Error::new(e).context(format!(
            "{}: not a valid {what} configuration",
            path.display()
        )),
        _ => e.into(),
    }
}

/// Applies command-line overrides to a preset's training configuration.
pub fn apply_overrides(config: TrainConfig, o: &ConfigOverrides) -> Result<TrainConfig> {
    overrides(o)?
        .train(config)
        .map_err(|e| refused(e, o, "training"))
}

/// Applies command-line overrides to a search configuration (`--restarts` sets the starts per
/// family and L1 weight, `--l1` the only L1 weight).
pub fn apply_search_overrides(config: SearchConfig, o: &ConfigOverrides) -> Result<SearchConfig> {
    overrides(o)?
        .search(config)
        .map_err(|e| refused(e, o, "search"))
}

/// Runs the default preset's search with its bars below the bars of `bars`; returns the model
/// and the wall time in seconds.
pub fn search_in(
    bars: &MultiProgress,
    task: &Task,
    config: &SearchConfig,
    quiet: bool,
) -> Result<(Model, f64)> {
    use eqln_core::search::{network_groups, search, shard_candidates, Observer, Shard};
    let networks = network_groups(task, &[]).len();
    let shown = crate::progress::SearchBars::new(
        shard_candidates(config, networks, Shard::WHOLE),
        config.schedule.epochs,
        quiet,
        Some(bars),
    );
    let observer = Observer {
        search: &|p| shown.search(p),
        training: &|p| shown.training(p),
        checkpoint: None,
        stop: None,
    };
    let start = Instant::now();
    let model = search(task, config, &[], &observer);
    shown.finish();
    Ok((model?, start.elapsed().as_secs_f64()))
}

/// Trains with a progress bar (below the bars of `within`, if given) and returns the report
/// and the wall time in seconds.
pub fn train_with_bar(
    within: Option<&MultiProgress>,
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
    quiet: bool,
    checkpoint: Option<&Path>,
) -> Result<(TrainReport, f64)> {
    let networks = groups.len().max(1);
    let bar = TrainingBar::new(
        networks,
        config.restarts,
        config.schedule.epochs,
        quiet,
        within,
    );
    let start = Instant::now();
    let writer = CheckpointWriter::new(checkpoint);
    let report = train_with_checkpoint(task, config, groups, &|p| bar.update(p), &|m| {
        writer.save(m)
    });
    bar.finish();
    writer.tell_failure();
    Ok((report?, start.elapsed().as_secs_f64()))
}

/// Writes the checkpoints of a run to its `--checkpoint` file, if it has one. A failed write
/// does not stop training: the first failure is told as a warning when the run ends.
pub struct CheckpointWriter<'a> {
    path: Option<&'a Path>,
    failure: Mutex<Option<anyhow::Error>>,
}

impl<'a> CheckpointWriter<'a> {
    /// A writer to `path` (none: every save is a no-op).
    pub fn new(path: Option<&'a Path>) -> CheckpointWriter<'a> {
        CheckpointWriter {
            path,
            failure: Mutex::new(None),
        }
    }

    /// Whether the run has a checkpoint file.
    pub fn is_on(&self) -> bool {
        self.path.is_some()
    }

    /// Saves `model`, keeping the first failure.
    pub fn save(&self, model: &Model) {
        let Some(path) = self.path else { return };
        if let Err(e) = model.save(path) {
            if let Ok(mut f) = self.failure.lock() {
                f.get_or_insert_with(|| anyhow::Error::new(e).context("writing the checkpoint"));
            }
        }
    }

    /// Tells the first failed write, if there was one.
    pub fn tell_failure(self) {
        if let Some(e) = self.failure.into_inner().ok().flatten() {
            eqln_cli::exit::tell(&format!("eqln: warning: {e:#}"));
        }
    }
}
