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
//! The stages, in order: [`run_shard`] (the brackets, [`bracket`]), then in [`merge`] the
//! bracket finalists of every shard, the sibling seeds ([`seeded`]), symbolic refinement of
//! the best candidates ([`refine`], with [`swap`]), and the front and pick of each network.

mod bracket;
pub mod data;
pub mod edge;
pub mod front;
pub mod levels;
pub mod polish;
pub mod prune;
mod refine;
mod seeded;
pub mod space;
mod swap;

pub use space::{Family, SearchSpace, UnitSet};

use std::sync::atomic::AtomicUsize;
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::json;

use crate::data::{Demonstration, Split, Task};
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::model::{LevelFace, Model, NetworkFront, SearchRecord, SubNetwork};
use crate::train::{InitConfig, Progress, DEFAULT_INIT, PAPER_LEARNING_RATE, PAPER_PHASE_ENDS};
use crate::train::{DEFAULT_FINAL_LR_FRACTION, DEFAULT_HOLDOUT_EVERY, PAPER_PRUNE_THRESHOLD};
use bracket::{run_bracket, BracketPlace, Tally};
use data::SearchData;
use edge::EdgeSplit;

/// Value of `"format"` in a shard file.
pub const SHARD_FORMAT: &str = "eqln-search-shard";
/// The shard-file version this build reads and writes.
pub const SHARD_VERSION: u64 = 2;

/// The pick rule, as the model file states it.
pub const PICK_RULE: &str = "per network: among the front candidates whose validation score \
    (errors below the round-off floor count as the floor) is within `pick_window` of the \
    lowest, the simplest front candidate if it is one of them, else the one with the largest \
    drop of ln(score) per added parameter from its predecessor on the front";

/// Everything that determines a search (with the demonstrations, it determines the model).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchConfig {
    /// The candidate space.
    pub space: SearchSpace,
    /// Adam epochs of every candidate (the three phases of §3.4 over them).
    pub epochs: usize,
    /// Mini-batch size.
    pub batch_size: usize,
    /// Adam learning rate.
    pub learning_rate: f64,
    /// Learning rate at the last epoch as a fraction of the first (phase 3 decays to it).
    pub final_lr_fraction: f64,
    /// End of phase 1 and of phase 2 as fractions of `epochs`.
    pub phase_ends: [f64; 2],
    /// Magnitude pruning threshold of phase 3.
    pub prune_threshold: f64,
    /// Initial weights.
    pub init: InitConfig,
    /// Seed of every random stream.
    pub seed: u64,
    /// Levenberg–Marquardt iterations per rung of the successive halving.
    pub polish_iterations: Vec<usize>,
    /// Each rung keeps the best `1/eta` of the candidates.
    pub eta: usize,
    /// Candidates per bracket that are pruned, refitted and compared across brackets.
    pub finalists: usize,
    /// Most samples per fitted or validation set (every k-th time step beyond it).
    pub max_samples: usize,
    /// Every `holdout_every`-th time step of the inner demonstrations is held out.
    pub holdout_every: usize,
    /// Largest contribution of a term pruning tries (fraction of the outputs' RMS).
    pub term_tolerance: f64,
    /// Relative growth of the validation score a pruned term may cost.
    pub term_slack: f64,
    /// Most terms tried per finalist.
    pub term_attempts: usize,
    /// Candidates within this factor of the lowest validation score compete in the pick.
    pub pick_window: f64,
    /// Levenberg–Marquardt iterations of each face's refit in the level check
    /// ([`levels`]); 0 turns the check off (and is what model files written before it read
    /// as).
    #[serde(default)]
    pub level_iterations: usize,
    /// After the brackets, start every network once more from each other network's pick
    /// ([`seeded`]); off in model files written before it.
    #[serde(default)]
    pub sibling_seeds: bool,
    /// Finalists per network that symbolic refinement edits after the brackets and sibling
    /// seeds ([`refine`]); 0 turns it off (and is what model files written before it read as).
    #[serde(default)]
    pub refine_candidates: usize,
    /// Most term drops refinement tries per candidate.
    #[serde(default)]
    pub refine_attempts: usize,
}

/// The paper's six units (§3.2, eq. 2).
pub const PAPER_UNITS: &[&str] = &["id", "sin", "cos", "sigmoid", "mul", "sech"];
/// The paper's units and the wider library (`exp`, square, division, Gaussian).
pub const WIDE_UNITS: &[&str] = &[
    "id", "sin", "cos", "sigmoid", "mul", "sech", "exp", "square", "div", "gauss",
];

impl SearchConfig {
    /// The `default` preset's search (docs/training.md gives the measurements behind it).
    pub fn standard() -> SearchConfig {
        SearchConfig {
            space: SearchSpace {
                unit_sets: vec![
                    UnitSet::new(PAPER_UNITS, &[[1, 1], [2, 1], [3, 1]]),
                    UnitSet::new(&["id", "sin", "cos", "sigmoid", "mul"], &[[1, 1], [1, 2]]),
                    UnitSet::new(&["id", "sin", "cos", "mul"], &[[1, 1], [1, 2], [2, 1]])
                        .with_starts(8),
                    UnitSet::new(
                        &["id", "mul", "exp", "square", "gauss"],
                        &[[1, 1], [2, 1], [3, 1]],
                    ),
                    UnitSet::new(WIDE_UNITS, &[[1, 1], [2, 1]]),
                    UnitSet::new(&["id", "mul", "gauss"], &[[2, 1], [3, 1]]).with_pass_through(),
                ],
                l1: vec![0.0, 4e-6, 4e-5, 4e-4],
                starts: 4,
            },
            epochs: 3000,
            batch_size: 150,
            learning_rate: PAPER_LEARNING_RATE,
            final_lr_fraction: DEFAULT_FINAL_LR_FRACTION,
            phase_ends: PAPER_PHASE_ENDS,
            prune_threshold: PAPER_PRUNE_THRESHOLD,
            init: DEFAULT_INIT,
            seed: 0,
            polish_iterations: vec![100, 400, 1500],
            eta: 3,
            finalists: 1,
            max_samples: 2000,
            holdout_every: DEFAULT_HOLDOUT_EVERY,
            term_tolerance: 0.01,
            term_slack: 0.02,
            term_attempts: 24,
            pick_window: 1.5,
            level_iterations: 100,
            sibling_seeds: true,
            refine_candidates: 3,
            refine_attempts: 64,
        }
    }

    /// The smaller search of `eqln demo`: one hidden layer, the paper's units with and without
    /// sech, two L1 weights, eight starts each.
    pub fn demo() -> SearchConfig {
        let mut c = SearchConfig::standard();
        c.space = SearchSpace {
            unit_sets: vec![
                UnitSet::new(PAPER_UNITS, &[[1, 1]]),
                UnitSet::new(&["id", "sin", "cos", "sigmoid", "mul"], &[[1, 1]]),
            ],
            l1: vec![0.0, 4e-6],
            starts: 8,
        };
        c
    }

    /// This configuration with the keys of a JSON object merged over it (`--config FILE`).
    pub fn with_json_patch(self, text: &str) -> Result<SearchConfig> {
        let bad = |reason: String| Error::InvalidConfig {
            field: "config",
            reason,
        };
        let patch: serde_json::Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not valid JSON: {e}")))?;
        if !patch.is_object() {
            return Err(bad("expected a JSON object of configuration keys".into()));
        }
        let mut base = serde_json::to_value(&self).map_err(|e| bad(e.to_string()))?;
        crate::train::merge_json(&mut base, patch);
        serde_path_to_error::deserialize(base)
            .map_err(|e| bad(format!("at {}: {}", e.path(), e.inner())))
    }

    /// Whether symbolic refinement runs ([`refine`]): it needs candidates and attempts.
    pub fn refines(&self) -> bool {
        self.refine_candidates > 0 && self.refine_attempts > 0
    }

    /// Checks every value.
    pub fn check(self) -> Result<SearchConfig> {
        let bad = |field, reason: String| Err(Error::InvalidConfig { field, reason });
        if let Err(e) = self.space.check() {
            return bad("space", e.0);
        }
        // The Adam part is checked as the trainer's configuration.
        if let Some(family) = self.space.families().first() {
            // The input count only sets pass-through identity units, which check() ignores.
            bracket::train_config_for(&self, family, 0.0, 1).check()?;
        }
        if self.polish_iterations.is_empty() || self.polish_iterations.len() > 8 {
            return bad("polish_iterations", "needs 1 to 8 rungs".into());
        }
        if self.polish_iterations.iter().any(|&n| n > 100_000) {
            return bad("polish_iterations", "at most 100 000 per rung".into());
        }
        if self.eta < 2 {
            return bad("eta", format!("{} must be at least 2", self.eta));
        }
        let smallest = self.space.smallest_bracket();
        if self.finalists == 0 || self.finalists > smallest {
            return bad(
                "finalists",
                format!("must be 1 to {smallest} (candidates of the smallest bracket)"),
            );
        }
        if self.max_samples < 10 {
            return bad("max_samples", "must be at least 10".into());
        }
        for (field, v) in [
            ("term_tolerance", self.term_tolerance),
            ("term_slack", self.term_slack),
        ] {
            if v.is_nan() || v < 0.0 {
                return bad(field, format!("{v} is not a non-negative number"));
            }
        }
        if self.level_iterations > 100_000 {
            return bad("level_iterations", "at most 100 000".into());
        }
        if self.refine_candidates > 16 {
            return bad("refine_candidates", "at most 16".into());
        }
        if self.refine_attempts > 10_000 {
            return bad("refine_attempts", "at most 10 000".into());
        }
        if !(self.pick_window.is_finite() && self.pick_window >= 1.0) {
            return bad(
                "pick_window",
                format!("{} must be at least 1", self.pick_window),
            );
        }
        Ok(self)
    }
}

/// Most shards a search is cut into (`--shard K/N` and the merge both refuse more).
pub const MAX_SHARDS: usize = 100_000;

/// Which share of the brackets a process runs: bracket `b` belongs to shard `b mod count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index of this share.
    pub index: usize,
    /// Number of shares.
    pub count: usize,
}

impl Shard {
    /// The whole search in one process.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` with `0 ≤ K < N`.
    pub fn parse(text: &str) -> std::result::Result<Shard, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{}`: expected K/N", crate::names::shown(text)))?;
        let parse = |s: &str| s.trim().parse::<usize>().ok();
        match (parse(k), parse(n)) {
            (Some(index), Some(count)) if count >= 1 && index < count && count <= MAX_SHARDS => {
                Ok(Shard { index, count })
            }
            _ => Err(format!(
                "`{}`: expected K/N with 0 <= K < N <= {MAX_SHARDS}",
                crate::names::shown(text)
            )),
        }
    }

    fn takes(self, bracket: usize) -> bool {
        bracket % self.count == self.index
    }
}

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
    /// With the whole search in one process: after every finished bracket, once every network
    /// has a finished bracket, the model the finished brackets give (its `training` record
    /// says it is a checkpoint).
    pub checkpoint: Option<&'a (dyn Fn(&Model) + Sync)>,
    /// Whether to stop now (`eqln train --time-budget`: whether the budget has run out),
    /// asked before each bracket and between polishing rungs: brackets not started by then
    /// are skipped, and a running bracket skips its later rungs and finishes the candidates it
    /// has. The model then comes from the finished brackets, and says so. A budget makes the
    /// result depend on the machine's speed; without one (`None`) the search is deterministic.
    pub stop: Option<&'a (dyn Fn() -> bool + Sync)>,
}

/// The task as the model records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelHeader {
    /// Task name.
    pub task: String,
    /// Parameter names.
    pub params: Vec<String>,
    /// Time name.
    pub time: String,
    /// Output names.
    pub outputs: Vec<String>,
    /// Feature box.
    pub feature_box: Vec<[f64; 2]>,
    /// Training box.
    pub training_box: Vec<[f64; 2]>,
    /// Time range.
    pub time_range: [f64; 2],
    /// Workspace `[min, max]`, if any.
    pub workspace: Option<[Vec<f64>; 2]>,
}

/// One bracket's finalists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BracketResult {
    /// Bracket index.
    pub bracket: usize,
    /// Its finalists, pruned and refitted.
    pub finalists: Vec<crate::model::FrontEntry>,
}

/// What one shard of a search produced: the unit [`merge`] combines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardResult {
    /// Always [`SHARD_FORMAT`].
    pub format: String,
    /// Always [`SHARD_VERSION`].
    pub version: u64,
    /// `[index, count]`.
    pub shard: [usize; 2],
    /// Hash of the configuration, the network groups and the training demonstrations: shards
    /// of different searches are refused.
    pub fingerprint: String,
    /// The task.
    pub header: ModelHeader,
    /// The configuration.
    pub config: SearchConfig,
    /// Model outputs per network.
    pub groups: Vec<Vec<usize>>,
    /// `"edge"` or `"time-steps"`.
    pub selection: String,
    /// Task parameters of the edge demonstrations.
    pub edge: Vec<Vec<f64>>,
    /// The faces of the level check.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub levels: Vec<LevelFace>,
    /// Round-off floor of the validation score, per network.
    pub floors: Vec<f64>,
    /// Finalists of this shard's brackets, in bracket order.
    pub brackets: Vec<BracketResult>,
    /// The training demonstrations, which the merge needs for the sibling seeds; checked
    /// against the fingerprint. (Absent in version-1 shards, which the merge refuses by their
    /// version.)
    #[serde(default)]
    pub demos: Vec<Demonstration>,
    /// Whether every bracket of the shard ran: false when a time budget ran out first. Such a
    /// shard is not written to a file (`--time-budget` and `--shard` do not go together), so
    /// the field is not either.
    #[serde(skip, default = "complete_by_default")]
    pub complete: bool,
}

fn complete_by_default() -> bool {
    true
}

/// The search's samples of every network, with the edge split they come from.
fn search_data(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
) -> (Option<EdgeSplit>, Vec<SearchData>) {
    let split = SearchData::edge_split(task);
    let data = groups
        .iter()
        .map(|cols| {
            SearchData::new(
                task,
                split.as_ref(),
                cols,
                config.holdout_every,
                config.max_samples,
            )
        })
        .collect();
    (split, data)
}

/// The networks of a search: `groups`, or one network per output when it is empty.
pub fn network_groups(task: &Task, groups: &[Vec<usize>]) -> Vec<Vec<usize>> {
    if groups.is_empty() {
        (0..task.outputs.len()).map(|o| vec![o]).collect()
    } else {
        groups.to_vec()
    }
}

/// Candidates one shard trains, over all its brackets.
pub fn shard_candidates(config: &SearchConfig, groups: usize, shard: Shard) -> usize {
    let families = config.space.families();
    (0..groups * families.len())
        .filter(|&b| shard.takes(b))
        .map(|b| config.space.per_bracket(&families[b % families.len()]))
        .sum()
}

fn fnv(hash: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *hash ^= u64::from(*b);
        *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

fn fingerprint(task: &Task, config: &SearchConfig, groups: &[Vec<usize>]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    fnv(
        &mut h,
        serde_json::to_string(config).unwrap_or_default().as_bytes(),
    );
    fnv(&mut h, format!("{groups:?}").as_bytes());
    for (_, demo) in task.demos_in(Split::Training) {
        for v in demo.gamma.iter().chain(&demo.time).chain(&demo.values) {
            fnv(&mut h, &v.to_bits().to_le_bytes());
        }
    }
    format!("{h:016x}")
}

fn header(task: &Task) -> ModelHeader {
    ModelHeader {
        task: task.name.clone(),
        params: task.params.clone(),
        time: task.time.clone(),
        outputs: task.outputs.clone(),
        feature_box: task.domain.feature_box.clone(),
        training_box: task.domain.training_box.clone(),
        time_range: task.domain.time,
        workspace: task
            .workspace
            .as_ref()
            .map(|w| [w.min.clone(), w.max.clone()]),
    }
}

/// Runs the brackets of `shard`.
pub fn run_shard(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    shard: Shard,
    observer: &Observer<'_>,
) -> Result<ShardResult> {
    let config = config.clone().check()?;
    let groups = network_groups(task, groups);
    crate::train::check_groups(&groups, task.outputs.len())?;
    if task.count(Split::Training) == 0 {
        return Err(Error::InvalidTask {
            task: task.name.clone(),
            reason: "no training demonstrations".into(),
        });
    }
    let (split, data) = search_data(task, &config, &groups);
    let floors: Vec<f64> = data
        .iter()
        .map(|d| {
            let v = if d.edge.is_empty() { &d.steps } else { &d.edge };
            let mean_sq = v.y.iter().map(|y| y * y).sum::<f64>() / v.y.len().max(1) as f64;
            1e-16 * mean_sq.max(f64::MIN_POSITIVE)
        })
        .collect();
    let families = config.space.families();
    // Family-major order, so that under a time budget every network gets its first families
    // before any gets its last; results are put back in bracket order below.
    let (nf, ng) = (families.len(), groups.len());
    let brackets: Vec<usize> = (0..nf)
        .flat_map(|f| (0..ng).map(move |g| g * nf + f))
        .filter(|&b| shard.takes(b))
        .collect();
    let total = shard_candidates(&config, groups.len(), shard);
    let done = AtomicUsize::new(0);
    let best = Mutex::new(f64::INFINITY);
    let report = |done: usize, best: f64| (observer.search)(&SearchProgress { done, total, best });
    let tally = Tally {
        done: &done,
        best: &best,
        report: &report,
        training: observer.training,
        stop: observer.stop,
    };
    (observer.search)(&SearchProgress {
        done: 0,
        total,
        best: f64::INFINITY,
    });
    let edge = split
        .as_ref()
        .map(|s| {
            s.edge
                .iter()
                .map(|&i| task.demos[i].gamma.clone())
                .collect()
        })
        .unwrap_or_default();
    // Recorded only where the check runs; every network has the same faces.
    let levels = match data.first() {
        Some(d) if config.level_iterations > 0 => d
            .faces
            .iter()
            .map(|f| LevelFace {
                param: f.param,
                level: f.level,
                demos: f.demos,
            })
            .collect(),
        _ => Vec::new(),
    };
    let mut result = ShardResult {
        format: SHARD_FORMAT.into(),
        version: SHARD_VERSION,
        shard: [shard.index, shard.count],
        fingerprint: fingerprint(task, &config, &groups),
        header: header(task),
        selection: if split.is_some() {
            "edge"
        } else {
            "time-steps"
        }
        .into(),
        config: config.clone(),
        groups: groups.clone(),
        edge,
        levels,
        floors: floors.clone(),
        brackets: Vec::new(),
        demos: task
            .demos_in(Split::Training)
            .map(|(_, d)| d.clone())
            .collect(),
        complete: true,
    };
    let finished: Mutex<Vec<BracketResult>> = Mutex::new(Vec::new());
    let started: Vec<std::sync::atomic::AtomicBool> = (0..groups.len())
        .map(|_| std::sync::atomic::AtomicBool::new(false))
        .collect();
    let checkpoint = observer.checkpoint.filter(|_| shard == Shard::WHOLE);
    let results: Vec<Option<BracketResult>> = brackets
        .par_iter()
        .map(|&b| {
            let (g, f) = (b / families.len(), b % families.len());
            let place = BracketPlace {
                group: g,
                family_index: f,
                family: &families[f],
                domain: &task.domain,
                floor: floors[g],
                outputs: &groups[g],
            };
            // Out of time, a bracket still runs if it is its network's first, so that every
            // network has a candidate.
            if started[g].swap(true, std::sync::atomic::Ordering::Relaxed) && tally.out_of_time() {
                return None;
            }
            let done = BracketResult {
                bracket: b,
                finalists: run_bracket(&data[g], &place, &config, &tally),
            };
            if let Some(save) = checkpoint {
                let mut all = match finished.lock() {
                    Ok(f) => f,
                    Err(poisoned) => poisoned.into_inner(),
                };
                all.push(done.clone());
                let mut slots: Vec<Option<&BracketResult>> =
                    vec![None; groups.len() * families.len()];
                for r in all.iter() {
                    slots[r.bracket] = Some(r);
                }
                if let Ok(mut model) = assemble(&result, bracket_finalists(&result, &slots)) {
                    model.training = json!({ "checkpoint": true, "finished_brackets": all.len() });
                    save(&model);
                }
            }
            Some(done)
        })
        .collect();
    result.complete = results.iter().all(Option::is_some);
    let mut results: Vec<BracketResult> = results.into_iter().flatten().collect();
    results.sort_by_key(|r| r.bracket);
    result.brackets = results;
    Ok(result)
}

/// Combines the shards of one search into its model: per network, the finalists of every
/// bracket in bracket order, their Pareto front and the pick.
pub fn merge(shards: &[ShardResult]) -> Result<Model> {
    let bad = |reason: String| Error::InvalidShards { reason };
    let Some(first) = shards.first() else {
        return Err(bad("no shards".into()));
    };
    let count = first.shard[1];
    // Checked before anything is sized by it: the count comes from the file.
    if count == 0 || count > MAX_SHARDS {
        return Err(bad(format!(
            "shard {}/{count}: a search has 1 to {MAX_SHARDS} shards",
            first.shard[0]
        )));
    }
    let mut seen = vec![false; count];
    for s in shards {
        if s.format != SHARD_FORMAT || s.version != SHARD_VERSION {
            return Err(bad(format!(
                "shard {}/{} is not a version-{SHARD_VERSION} eqln search shard",
                s.shard[0], s.shard[1]
            )));
        }
        if s.fingerprint != first.fingerprint || s.shard[1] != count {
            return Err(bad(format!(
                "shard {}/{} belongs to another search (fingerprint {}, expected {} of {count} shards)",
                s.shard[0], s.shard[1], s.fingerprint, first.fingerprint
            )));
        }
        let k = s.shard[0];
        if k >= count || std::mem::replace(&mut seen[k], true) {
            return Err(bad(format!(
                "shard {k}/{count} is given twice or out of range"
            )));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(bad(format!("shard {k}/{count} is missing")));
    }
    check_shard_contents(shards)?;
    // The first shard's demonstrations are the ones its fingerprint names, and every other
    // shard records the same search.
    let task = shard_task(first)?;
    check_same_search(shards)?;
    let families = first.config.space.families().len();
    let mut by_bracket: Vec<Option<&BracketResult>> = vec![None; first.groups.len() * families];
    for s in shards {
        for b in &s.brackets {
            // check_shard_contents: every bracket is this search's and belongs to its shard.
            if let Some(slot) = by_bracket.get_mut(b.bracket) {
                if slot.replace(b).is_some() {
                    return Err(bad(format!("bracket {} is given twice", b.bracket)));
                }
            }
        }
    }
    let complete = shards.iter().all(|s| s.complete);
    if let Some(b) = by_bracket.iter().position(Option::is_none) {
        if complete {
            return Err(bad(format!("bracket {b} is in no shard")));
        }
    }
    let mut finalists = bracket_finalists(first, &by_bracket);
    if !complete {
        return assemble_partial(first, finalists, &by_bracket);
    }
    let config = &first.config;
    let seeds = config.sibling_seeds && first.groups.len() > 1;
    let refines = config.refines();
    if !seeds && !refines {
        return assemble(first, finalists);
    }
    let (_, data) = search_data(&task, config, &first.groups);
    let inputs = first.header.params.len() + 1;
    if seeds && !add_sibling_seeds(first, &mut finalists, &data, inputs, families) {
        // No finite candidate for some network: assemble says so.
        return assemble(first, finalists);
    }
    if refines {
        add_refined(first, &mut finalists, &data, inputs, families);
    }
    assemble(first, finalists)
}

/// Stage 2 of the merge: every network's sibling seeds ([`seeded`]) added to its finalists.
/// False, with nothing added, if some network has no finite candidate to seed from.
fn add_sibling_seeds(
    first: &ShardResult,
    finalists: &mut [Vec<crate::model::FrontEntry>],
    data: &[SearchData],
    inputs: usize,
    families: usize,
) -> bool {
    let mut siblings = Vec::with_capacity(first.groups.len());
    for (g, outputs) in first.groups.iter().enumerate() {
        let Some((_, picked)) = pick_among(&finalists[g], first.floors[g], &first.config) else {
            return false;
        };
        let entry = &finalists[g][picked];
        siblings.push(seeded::Sibling {
            data: &data[g],
            outputs,
            names: outputs
                .iter()
                .map(|&o| first.header.outputs[o].as_str())
                .collect::<Vec<_>>()
                .join(", "),
            floor: first.floors[g],
            picked: entry,
            network: entry.network_for(inputs),
        });
    }
    let seeds = seeded::seeded_finalists(&siblings, &first.config, families);
    for (mine, more) in finalists.iter_mut().zip(seeds) {
        mine.extend(more);
    }
    true
}

/// Stage 3 of the merge: every network's refined candidates ([`refine`]) added to its
/// finalists.
fn add_refined(
    first: &ShardResult,
    finalists: &mut [Vec<crate::model::FrontEntry>],
    data: &[SearchData],
    inputs: usize,
    families: usize,
) {
    let networks: Vec<refine::Refinable<'_>> = first
        .groups
        .iter()
        .enumerate()
        .map(|(g, outputs)| refine::Refinable {
            data: &data[g],
            outputs,
            floor: first.floors[g],
            finalists: &finalists[g],
        })
        .collect();
    let refined = refine::refined_finalists(&networks, &first.config, inputs, families);
    for (mine, more) in finalists.iter_mut().zip(refined) {
        mine.extend(more);
    }
}

/// Checks what the merge reads of shard files, which may come from anywhere: network groups
/// over the header's outputs, a floor per network, and finalists whose networks have the
/// shape of their network and finite scores.
fn check_shard_contents(shards: &[ShardResult]) -> Result<()> {
    for s in shards {
        let at = |place: String, reason: String| Error::InvalidShards {
            reason: format!("shard {}/{}: at {place}: {reason}", s.shard[0], s.shard[1]),
        };
        let h = &s.header;
        s.config
            .clone()
            .check()
            .map_err(|e| at("config".into(), e.to_string()))?;
        crate::train::check_groups(&s.groups, h.outputs.len())
            .map_err(|e| at("groups".into(), e.to_string()))?;
        if s.floors.len() != s.groups.len() || !s.floors.iter().all(|f| f.is_finite()) {
            return Err(at(
                "floors".into(),
                format!("expected {} finite numbers", s.groups.len()),
            ));
        }
        let families = s.config.space.families().len().max(1);
        let inputs = h.params.len() + 1;
        for (i, b) in s.brackets.iter().enumerate() {
            let Some(outputs) = s.groups.get(b.bracket / families) else {
                return Err(at(
                    format!("brackets[{i}].bracket"),
                    format!("{} is not a bracket of this search", b.bracket),
                ));
            };
            if b.bracket % s.shard[1] != s.shard[0] {
                return Err(at(
                    format!("brackets[{i}].bracket"),
                    format!(
                        "bracket {} belongs to shard {}/{}, not to this one",
                        b.bracket,
                        b.bracket % s.shard[1],
                        s.shard[1]
                    ),
                ));
            }
            for (k, e) in b.finalists.iter().enumerate() {
                e.check(&format!("brackets[{i}].finalists[{k}]"), outputs, inputs)
                    .map_err(|(place, reason)| at(place, reason))?;
            }
        }
    }
    Ok(())
}

/// Checks that every shard records the same search as the first: the same task header,
/// configuration, networks, selection, edge and level faces, floors and training
/// demonstrations (the fingerprint covers only some of these, and a merge reads them from the
/// first shard alone).
fn check_same_search(shards: &[ShardResult]) -> Result<()> {
    let Some(first) = shards.first() else {
        return Ok(());
    };
    for s in &shards[1..] {
        let fields = [
            ("header", s.header != first.header),
            ("config", s.config != first.config),
            ("groups", s.groups != first.groups),
            ("selection", s.selection != first.selection),
            ("edge", s.edge != first.edge),
            ("levels", s.levels != first.levels),
            ("floors", s.floors != first.floors),
            ("demos", s.demos != first.demos),
        ];
        let differs = fields.iter().find(|(_, d)| *d).map(|(f, _)| *f);
        if let Some(field) = differs {
            return Err(Error::InvalidShards {
                reason: format!(
                    "shard {}/{}: at {field}: differs from shard {}/{} of the same search",
                    s.shard[0], s.shard[1], first.shard[0], first.shard[1]
                ),
            });
        }
    }
    Ok(())
}

/// The task a shard was run on, rebuilt from its header and training demonstrations and
/// checked against its fingerprint.
fn shard_task(meta: &ShardResult) -> Result<Task> {
    let h = &meta.header;
    let bad = |reason: String| Error::InvalidShards { reason };
    let task = Task::new(
        h.task.clone(),
        h.params.clone(),
        h.time.clone(),
        h.outputs.clone(),
        Domain {
            feature_box: h.feature_box.clone(),
            training_box: h.training_box.clone(),
            time: h.time_range,
        },
        h.workspace.as_ref().map(|[min, max]| Workspace {
            min: min.clone(),
            max: max.clone(),
        }),
        meta.demos.clone(),
    )
    .map_err(|e| bad(format!("the training demonstrations of the shards: {e}")))?;
    if task.count(Split::Training) != task.demos.len()
        || fingerprint(&task, &meta.config, &meta.groups) != meta.fingerprint
    {
        return Err(bad(
            "the training demonstrations of the shards do not match their fingerprint".into(),
        ));
    }
    Ok(task)
}

/// Per network, the finalists of its brackets in `by_bracket` (indexed by bracket; missing
/// ones are skipped), in bracket order.
fn bracket_finalists(
    meta: &ShardResult,
    by_bracket: &[Option<&BracketResult>],
) -> Vec<Vec<crate::model::FrontEntry>> {
    let families = meta.config.space.families().len();
    (0..meta.groups.len())
        .map(|g| {
            by_bracket[g * families..(g + 1) * families]
                .iter()
                .flatten()
                .flat_map(|b| b.finalists.iter().cloned())
                .collect()
        })
        .collect()
}

/// The Pareto front of `finalists` (indices) and the position of the pick in it.
fn pick_among(
    finalists: &[crate::model::FrontEntry],
    floor: f64,
    config: &SearchConfig,
) -> Option<(Vec<usize>, usize)> {
    let points: Vec<front::Point> = finalists
        .iter()
        .map(|e| front::Point {
            complexity: e.complexity,
            error: e.score,
        })
        .collect();
    let on_front = front::front(&points, floor);
    let picked = front::pick(&points, &on_front, floor, config.pick_window)?;
    Some((on_front, picked))
}

/// The model of every network's `finalists`, with the search's metadata from `meta`.
fn assemble(meta: &ShardResult, finalists: Vec<Vec<crate::model::FrontEntry>>) -> Result<Model> {
    let h = &meta.header;
    let inputs = h.params.len() + 1;
    let mut fronts = Vec::new();
    let mut networks = Vec::new();
    for (g, (outputs, finalists)) in meta.groups.iter().zip(finalists).enumerate() {
        let floor = meta.floors[g];
        let Some((on_front, picked)) = pick_among(&finalists, floor, &meta.config) else {
            return Err(Error::InvalidTask {
                task: h.task.clone(),
                reason: format!(
                    "every candidate for the network of `{}` failed: its training diverged \
                     (the loss stopped being finite) or its validation error was not finite; \
                     a lower learning rate may help",
                    h.outputs[outputs[0]]
                ),
            });
        };
        let entries: Vec<crate::model::FrontEntry> =
            on_front.iter().map(|&i| finalists[i].clone()).collect();
        let position = on_front.iter().position(|&i| i == picked).unwrap_or(0);
        networks.push(SubNetwork {
            outputs: outputs.clone(),
            network: entries[position].network_for(inputs),
        });
        fronts.push(NetworkFront {
            outputs: outputs.clone(),
            finalists: finalists.len(),
            floor,
            picked: position,
            front: entries,
        });
    }
    let record = SearchRecord {
        selection: meta.selection.clone(),
        edge: meta.edge.clone(),
        levels: meta.levels.clone(),
        rule: PICK_RULE.into(),
        networks: fronts,
    };
    Ok(Model {
        params: h.params.clone(),
        time: h.time.clone(),
        outputs: h.outputs.clone(),
        domain: Domain {
            feature_box: h.feature_box.clone(),
            training_box: h.training_box.clone(),
            time: h.time_range,
        },
        workspace: h.workspace.as_ref().map(|[min, max]| Workspace {
            min: min.clone(),
            max: max.clone(),
        }),
        networks,
        training: json!({
            "preset": "default",
            "task": h.task,
            "config": meta.config,
            "search": record,
        }),
        meta: json!({ "tool": "eqln", "version": env!("CARGO_PKG_VERSION") }),
    })
}

/// The model of a search whose time budget ran out: the finished brackets' finalists, without
/// the sibling seeds (they start from every network's pick, which needs all brackets), and a
/// record of what ran. Refused with a clear reason if some network has no finished bracket.
fn assemble_partial(
    meta: &ShardResult,
    finalists: Vec<Vec<crate::model::FrontEntry>>,
    by_bracket: &[Option<&BracketResult>],
) -> Result<Model> {
    if let Some(g) = finalists.iter().position(Vec::is_empty) {
        let name = &meta.header.outputs[meta.groups[g][0]];
        return Err(Error::InvalidTask {
            task: meta.header.task.clone(),
            reason: format!(
                "the time budget ran out before any candidate for the network of `{}` was \
                 finished; give more time",
                crate::names::shown(name)
            ),
        });
    }
    let mut model = assemble(meta, finalists)?;
    let finished = by_bracket.iter().flatten().count();
    if let Some(obj) = model.training.as_object_mut() {
        obj.insert(
            "time_budget".into(),
            json!({ "finished_brackets": finished, "brackets": by_bracket.len() }),
        );
    }
    Ok(model)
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
