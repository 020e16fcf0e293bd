//! Training TP-EQLN models (paper §3.3–3.4): parallel restarts, each a three-phase run, and
//! selection of one start per network using training-domain data only.

mod adam;
mod config;
pub mod loss;
mod run;
mod schedule;

pub use adam::Adam;
pub use config::{
    Preset, TrainConfig, DEFAULT_HOLDOUT_EVERY, DEFAULT_L1, DEFAULT_RESTARTS, PAPER_L1,
    PAPER_PENALTY, PAPER_PENALTY_EVERY,
};
pub use run::{EpochLoss, Outcome, TrainData, Trainer};
pub use schedule::{
    InitConfig, Schedule, DEFAULT_FINAL_LR_FRACTION, DEFAULT_INIT, MAX_EPOCHS, PAPER_LEARNING_RATE,
    PAPER_PHASE_ENDS, PAPER_PRUNE_THRESHOLD,
};

use rayon::prelude::*;
use serde_json::json;

use crate::data::{Samples, Split, Task};
use crate::domain::Workspace;
use crate::error::{Error, Result};
use crate::evaluate::mse_per_demonstration;
use crate::model::{Model, SubNetwork};
pub(crate) use run::run as run_start;
use run::run;
pub(crate) use run::{mse_on, predict};

/// A progress report, sent every 0.5 % of the epochs of every start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Network index within the model.
    pub network: usize,
    /// Restart index.
    pub restart: usize,
    /// 0-based epoch just finished.
    pub epoch: usize,
    /// Total epochs.
    pub epochs: usize,
    /// Phase of that epoch (1, 2 or 3).
    pub phase: u8,
    /// Mean loss over the epoch's mini-batches.
    pub loss: f64,
}

/// One point of a start's loss history (recorded every 1 % of the epochs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HistoryPoint {
    /// 0-based epoch.
    pub epoch: usize,
    /// Phase of the epoch.
    pub phase: u8,
    /// Mean loss over the epoch (everything minimised).
    pub loss: f64,
    /// Mean data term over the epoch.
    pub data_loss: f64,
    /// Parameters not exactly zero at the end of the epoch.
    pub nonzero: usize,
}

/// Summary of one start.
#[derive(Clone, Debug, PartialEq)]
pub struct RestartSummary {
    /// Restart index.
    pub restart: usize,
    /// How it ended.
    pub outcome: Outcome,
    /// MSE on the samples it was fitted to.
    pub fit_mse: f64,
    /// MSE on the held-out training-domain samples, if any were held out.
    pub holdout_mse: Option<f64>,
    /// Parameters not exactly zero.
    pub nonzero: usize,
    /// Loss history.
    pub history: Vec<HistoryPoint>,
}

impl RestartSummary {
    /// The selection score: held-out MSE if there is a hold-out, else the fit MSE; infinite for
    /// a start that diverged.
    pub fn score(&self) -> f64 {
        match self.outcome {
            Outcome::Diverged { .. } => f64::INFINITY,
            Outcome::Completed => self.holdout_mse.unwrap_or(self.fit_mse),
        }
    }
}

/// Everything a training run produced.
#[derive(Clone, Debug)]
pub struct TrainReport {
    /// The trained model with its training record.
    pub model: Model,
    /// Per network: every start's summary.
    pub restarts: Vec<Vec<RestartSummary>>,
    /// Per network: the selected start.
    pub selected: Vec<usize>,
}

/// Picks the start with the lowest score; ties go to fewer non-zero parameters, then the lower
/// index. `None` when every start diverged.
pub fn select(summaries: &[RestartSummary]) -> Option<usize> {
    summaries
        .iter()
        .filter(|s| s.outcome == Outcome::Completed && s.score().is_finite())
        .min_by(|a, b| {
            a.score()
                .total_cmp(&b.score())
                .then(a.nonzero.cmp(&b.nonzero))
                .then(a.restart.cmp(&b.restart))
        })
        .map(|s| s.restart)
}

/// Trains a model on a task's training demonstrations.
///
/// `groups` lists, per network, the output columns it produces (every output exactly once);
/// pass `&[]` for one network producing all outputs. Starts run in parallel on rayon's pool and
/// the result does not depend on the number of threads.
pub fn train(
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
    progress: &(dyn Fn(&Progress) + Sync),
) -> Result<TrainReport> {
    train_with_checkpoint(task, config, groups, progress, &|_| {})
}

/// [`train`], calling `checkpoint` with the best model so far whenever a finished start
/// improves it (by the same selection rule as the final choice). A checkpoint model needs a
/// network for every output, so with several networks checkpoints begin during the last one.
/// Its `training` record only says that it is a checkpoint.
pub fn train_with_checkpoint(
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
    progress: &(dyn Fn(&Progress) + Sync),
    checkpoint: &(dyn Fn(&Model) + Sync),
) -> Result<TrainReport> {
    let config = config.clone().check()?;
    let d = task.outputs.len();
    let all: Vec<Vec<usize>> = vec![(0..d).collect()];
    let groups = if groups.is_empty() { &all[..] } else { groups };
    check_groups(groups, d)?;
    let mut networks = Vec::with_capacity(groups.len());
    let mut restarts = Vec::with_capacity(groups.len());
    let mut selected = Vec::with_capacity(groups.len());
    for (g, columns) in groups.iter().enumerate() {
        // Checkpoints need every network, so they come during the last one.
        let watch = (g + 1 == groups.len()).then_some(checkpoint);
        let run = NetworkRun {
            task,
            config: &config,
            index: g,
            columns,
        };
        let (sub, summaries, best) = run.train(&networks, progress, watch)?;
        networks.push(sub);
        restarts.push(summaries);
        selected.push(best);
    }
    let mut model = task_model(task, networks, serde_json::Value::Null);
    model.training = training_record(task, &config, &model, &restarts, &selected);
    Ok(TrainReport {
        model,
        restarts,
        selected,
    })
}

/// One network of a training run: the outputs it produces.
struct NetworkRun<'a> {
    task: &'a Task,
    config: &'a TrainConfig,
    /// Its index among the run's networks.
    index: usize,
    columns: &'a [usize],
}

impl NetworkRun<'_> {
    /// Runs every start in parallel; returns the selected one, every start's summary and the
    /// selected index. With `checkpoint`, each finished start that improves the selection is
    /// passed on as a model, after the `earlier` networks.
    fn train(
        &self,
        earlier: &[SubNetwork],
        progress: &(dyn Fn(&Progress) + Sync),
        checkpoint: Option<&(dyn Fn(&Model) + Sync)>,
    ) -> Result<(SubNetwork, Vec<RestartSummary>, usize)> {
        let (task, config, columns) = (self.task, self.config, self.columns);
        let (fit, holdout) = Samples::training_split(task, columns, config.holdout_every);
        if fit.is_empty() {
            return Err(Error::InvalidTask {
                task: task.name.clone(),
                reason: "no training samples".into(),
            });
        }
        let workspace = task.workspace.as_ref().map(|w| Workspace {
            min: columns.iter().map(|&c| w.min[c]).collect(),
            max: columns.iter().map(|&c| w.max[c]).collect(),
        });
        let data = TrainData {
            fit: &fit,
            holdout: &holdout,
            domain: &task.domain,
            workspace: workspace.as_ref(),
            network: self.index,
        };
        // Finished starts of this network so far, and the selection among them.
        let finished: std::sync::Mutex<(Vec<RestartSummary>, Option<usize>)> =
            std::sync::Mutex::new((Vec::new(), None));
        let results: Vec<_> = (0..config.restarts)
            .into_par_iter()
            .map(|r| {
                let res = run(&data, config, r, progress);
                if let Some(checkpoint) = checkpoint {
                    let mut guard = match finished.lock() {
                        Ok(g) => g,
                        Err(poisoned) => poisoned.into_inner(),
                    };
                    let (done, best) = &mut *guard;
                    done.push(summary(r, &res, Vec::new()));
                    let now = select(done);
                    if now == Some(r) && now != *best {
                        *best = now;
                        let mut nets: Vec<SubNetwork> = earlier.to_vec();
                        nets.push(SubNetwork {
                            outputs: columns.to_vec(),
                            network: res.network.clone(),
                        });
                        let training = json!({ "checkpoint": true, "finished_starts": done.len() });
                        checkpoint(&task_model(task, nets, training));
                    }
                }
                res
            })
            .collect();
        let summaries: Vec<RestartSummary> = results
            .iter()
            .enumerate()
            .map(|(r, res)| summary(r, res, res.history.clone()))
            .collect();
        let Some(best) = select(&summaries) else {
            return Err(diverged(&summaries));
        };
        let Some(result) = results.into_iter().nth(best) else {
            unreachable!("selected start {best} exists");
        };
        let sub = SubNetwork {
            outputs: columns.to_vec(),
            network: result.network,
        };
        Ok((sub, summaries, best))
    }
}

/// Start `restart`'s summary, with `history`.
fn summary(restart: usize, res: &run::RunResult, history: Vec<HistoryPoint>) -> RestartSummary {
    RestartSummary {
        restart,
        outcome: res.outcome,
        fit_mse: res.fit_mse,
        holdout_mse: res.holdout_mse,
        nonzero: res.network.nonzero_count(),
        history,
    }
}

/// The error when no start finished: the first start's divergence.
fn diverged(summaries: &[RestartSummary]) -> Error {
    let (restart, epoch, loss) = summaries
        .iter()
        .find_map(|s| match s.outcome {
            Outcome::Diverged { epoch, loss } => Some((s.restart, epoch, loss)),
            Outcome::Completed => None,
        })
        .unwrap_or((0, 0, f64::NAN));
    Error::Diverged {
        epoch,
        restart,
        loss,
    }
}

/// A model of `task` made of `networks`, with the `training` record.
fn task_model(task: &Task, networks: Vec<SubNetwork>, training: serde_json::Value) -> Model {
    Model {
        params: task.params.clone(),
        time: task.time.clone(),
        outputs: task.outputs.clone(),
        domain: task.domain.clone(),
        workspace: task.workspace.clone(),
        networks,
        training,
        meta: json!({ "tool": "eqln", "version": env!("CARGO_PKG_VERSION") }),
    }
}

/// Checks that `groups` produce every one of `d` outputs exactly once.
pub(crate) fn check_groups(groups: &[Vec<usize>], d: usize) -> Result<()> {
    let mut seen = vec![false; d];
    for g in groups {
        if g.is_empty() {
            return Err(Error::InvalidConfig {
                field: "networks",
                reason: "a network must produce at least one output".into(),
            });
        }
        for &c in g {
            if c >= d || seen[c] {
                return Err(Error::InvalidConfig {
                    field: "networks",
                    reason: format!("output {c} is out of range or produced twice"),
                });
            }
            seen[c] = true;
        }
    }
    if seen.iter().any(|s| !s) {
        return Err(Error::InvalidConfig {
            field: "networks",
            reason: "every output must be produced by one network".into(),
        });
    }
    Ok(())
}

fn training_record(
    task: &Task,
    config: &TrainConfig,
    model: &Model,
    restarts: &[Vec<RestartSummary>],
    selected: &[usize],
) -> serde_json::Value {
    let eval = mse_per_demonstration(model, task);
    let nets: Vec<_> = restarts
        .iter()
        .zip(selected)
        .map(|(summaries, &best)| {
            json!({
                "selected_restart": best,
                "history": summaries[best].history.iter().map(|h| json!({
                    "epoch": h.epoch,
                    "phase": h.phase,
                    "loss": finite_or_null(h.loss),
                    "data_loss": finite_or_null(h.data_loss),
                    "nonzero_parameters": h.nonzero,
                })).collect::<Vec<_>>(),
                "restarts": summaries.iter().map(|s| json!({
                    "restart": s.restart,
                    "outcome": match s.outcome {
                        Outcome::Completed => json!("completed"),
                        Outcome::Diverged { epoch, .. } => json!({ "diverged_at_epoch": epoch }),
                    },
                    "fit_mse": finite_or_null(s.fit_mse),
                    "holdout_mse": s.holdout_mse.map(finite_or_null),
                    "nonzero_parameters": s.nonzero,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "task": task.name,
        "config": config,
        "networks": nets,
        "metrics": {
            "training_mse": eval.mean(Split::Training),
            "extrapolation_mse": eval.mean(Split::Extrapolation),
            "extrapolation_note": "measured after training; never used for selection",
            "nonzero_parameters": model.nonzero_count(),
        },
    })
}

fn finite_or_null(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}
