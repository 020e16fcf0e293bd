//! The `default` preset's structure search (SPEC §3, docs/training.md): candidates over unit
//! sets, depths, widths and L1 weights are trained on the inner training demonstrations,
//! their constants polished to convergence (Levenberg–Marquardt) and their terms pruned,
//! scored on the held-out edge demonstrations, and a Pareto front of complexity against that
//! score is kept per network, from which one candidate is picked by a stated rule.
//!
//! Nothing here knows which task it runs on: every choice comes from the configuration and
//! the demonstrations. The work is cut into brackets (a family for a network) that never look
//! at each other, so that a shard of them can run anywhere ([`run_shard`]) and [`merge`] gives
//! the result of the whole search bit for bit.
//!
//! The stages, in order:
//!
//! 1. [`run_shard`] ([`run`]): the brackets of one shard, each trained, polished, pruned and
//!    scored on its own ([`bracket`]); the whole search in one process fits its closed forms
//!    (stage 4's polynomials) before them, so that its checkpoints and a budget-stopped
//!    model hold them; then, where the configuration has one, the allocator's second round
//!    ([`allocator`]: more starts for each network's best families), which a sharded search
//!    runs in the merge;
//! 2. [`merge`] ([`merge`](mod@merge)): the shards checked against each other and their
//!    bracket finalists gathered per network;
//! 3. the sibling seeds ([`seeded`]);
//! 4. symbolic refinement of the best candidates (drops and swaps, [`refine`] with [`swap`])
//!    and of the simplest ones (products with an input, [`multiply`]), then the closed-form
//!    finalists ([`polynomial`], with the Laurent monomials of [`laurent`], the reciprocals of
//!    [`rational`] and, last, the scaled bases of [`scaled`]);
//! 5. the front and pick of each network, and the model (`assemble`).

pub mod allocator;
mod bracket;
mod closed_form;
pub mod conditioning;
mod config;
pub mod data;
pub mod edge;
pub mod front;
pub mod laurent;
pub mod levels;
mod merge;
mod multiply;
pub mod polish;
pub mod polynomial;
pub mod prune;
pub mod rational;
mod refine;
pub mod rule;
mod run;
pub mod scaled;
mod seeded;
mod shard;
pub mod small_subsets;
pub mod space;
mod swap;

pub use config::{SearchConfig, PAPER_UNITS, WIDE_UNITS};
pub use merge::merge;
pub use run::{network_groups, run_shard, shard_candidates, ROUND_OFF_FLOOR};
pub use shard::{
    BracketResult, ModelHeader, Shard, ShardResult, MAX_SHARDS, SHARD_FORMAT, SHARD_VERSION,
};
pub use space::{Family, SearchSpace, UnitSet};

use crate::data::Task;
use crate::error::Result;
use crate::model::Model;
use crate::train::Progress;

/// The pick rule, as the model file states it.
pub const PICK_RULE: &str = "per network: among the front candidates whose validation score \
    (errors below the round-off floor count as the floor) is within `pick_window` of the \
    lowest, the simplest front candidate if it is one of them, else the one with the largest \
    drop of ln(score) per added parameter from its predecessor on the front";

/// Progress of the whole search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchProgress {
    /// Candidates whose fate is decided.
    pub done: usize,
    /// Candidates of this process in all.
    pub total: usize,
    /// Lowest validation score so far (∞ before the first).
    pub best: f64,
}

/// Where the search reports progress.
pub struct Observer<'a> {
    /// After every decided candidate.
    pub search: &'a (dyn Fn(&SearchProgress) + Sync),
    /// Training progress of every start (as [`crate::train::train`] reports it).
    pub training: &'a (dyn Fn(&Progress) + Sync),
    /// With the whole search in one process: after the closed-form stage and after every
    /// finished bracket, once every network has a candidate, the model the closed forms and the
    /// finished brackets give (its `training` record says it is a checkpoint).
    pub checkpoint: Option<&'a (dyn Fn(&Model) + Sync)>,
    /// Whether to stop now (`eqln train --time-budget`: whether the budget has run out),
    /// asked before each bracket and between polishing rungs: brackets not started by then
    /// are skipped, and a running bracket skips its later rungs and finishes the candidates it
    /// has. The model then comes from the finished brackets and the closed forms, and says so. A budget makes the
    /// result depend on the machine's speed; without one (`None`) the search is deterministic.
    pub stop: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl Observer<'static> {
    /// An observer that reports nothing, never checkpoints and never stops the search early.
    pub fn quiet() -> Observer<'static> {
        Observer {
            search: &|_| {},
            training: &|_| {},
            checkpoint: None,
            stop: None,
        }
    }
}

/// The whole search in this process: [`run_shard`] of every bracket, then [`merge`].
pub fn search(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    observer: &Observer<'_>,
) -> Result<Model> {
    merge(&[run_shard(task, config, groups, Shard::WHOLE, observer)?])
}
