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
//! the best candidates ([`refine`], with [`swap`]) and of the simplest ones (products with an
//! input, [`multiply`]), and the front and pick of each network.

mod bracket;
mod config;
pub mod data;
pub mod edge;
pub mod front;
pub mod levels;
mod multiply;
pub mod polish;
pub mod prune;
mod refine;
mod seeded;
mod shard;
pub mod space;
mod swap;

pub use config::{SearchConfig, PAPER_UNITS, WIDE_UNITS};
pub use shard::{
    BracketResult, ModelHeader, Shard, ShardResult, MAX_SHARDS, SHARD_FORMAT, SHARD_VERSION,
};
pub use space::{Family, SearchSpace, UnitSet};

use std::sync::atomic::AtomicUsize;
use std::sync::Mutex;

use rayon::prelude::*;
use serde_json::json;

use crate::data::{Split, Task};
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::model::{LevelFace, Model, NetworkFront, SearchRecord, SubNetwork};
use crate::train::Progress;
use bracket::{run_bracket, BracketPlace, Tally};
use data::SearchData;
use edge::EdgeSplit;
use shard::{check_same_search, check_shard_contents, fingerprint, header, shard_task};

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

/// Validation scores below this fraction of the mean square of a network's validation outputs
/// count as equal: the relative MSE of round-off in f64 (the front's `floor`).
pub const ROUND_OFF_FLOOR: f64 = 1e-16;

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
    let floors = round_off_floors(&data);
    let families = config.space.families();
    let brackets = bracket_order(families.len(), groups.len(), shard);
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
    let mut result = shard_record(task, &config, &groups, shard, split.as_ref(), &data, floors);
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
                floor: result.floors[g],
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
                let slots = groups.len() * families.len();
                save_checkpoint(&result, &finished, &done, slots, save);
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

/// Per network, the score below which validation errors are round-off
/// ([`ROUND_OFF_FLOOR`] of the mean square of its validation outputs).
fn round_off_floors(data: &[SearchData]) -> Vec<f64> {
    data.iter()
        .map(|d| {
            let v = if d.edge.is_empty() { &d.steps } else { &d.edge };
            let mean_sq = v.y.iter().map(|y| y * y).sum::<f64>() / v.y.len().max(1) as f64;
            ROUND_OFF_FLOOR * mean_sq.max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// The brackets `shard` runs, family-major, so that under a time budget every network gets its
/// first families before any gets its last (results are put back in bracket order).
fn bracket_order(families: usize, groups: usize, shard: Shard) -> Vec<usize> {
    (0..families)
        .flat_map(|f| (0..groups).map(move |g| g * families + f))
        .filter(|&b| shard.takes(b))
        .collect()
}

/// The shard's result before its brackets: what it searched, on what, how it validates.
fn shard_record(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    shard: Shard,
    split: Option<&EdgeSplit>,
    data: &[SearchData],
    floors: Vec<f64>,
) -> ShardResult {
    let edge = split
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
    ShardResult {
        format: SHARD_FORMAT.into(),
        version: SHARD_VERSION,
        shard: [shard.index, shard.count],
        fingerprint: fingerprint(task, config, groups),
        header: header(task),
        selection: if split.is_some() {
            "edge"
        } else {
            "time-steps"
        }
        .into(),
        config: config.clone(),
        groups: groups.to_vec(),
        edge,
        levels,
        floors,
        brackets: Vec::new(),
        demos: task
            .demos_in(Split::Training)
            .map(|(_, d)| d.clone())
            .collect(),
        complete: true,
    }
}

/// Adds the bracket `done` to the `finished` ones and passes the model they give to `save`,
/// once every network has a finished bracket.
fn save_checkpoint(
    result: &ShardResult,
    finished: &Mutex<Vec<BracketResult>>,
    done: &BracketResult,
    slots: usize,
    save: &(dyn Fn(&Model) + Sync),
) {
    let mut all = match finished.lock() {
        Ok(f) => f,
        Err(poisoned) => poisoned.into_inner(),
    };
    all.push(done.clone());
    let mut by_bracket: Vec<Option<&BracketResult>> = vec![None; slots];
    for r in all.iter() {
        by_bracket[r.bracket] = Some(r);
    }
    if let Ok(mut model) = assemble(result, bracket_finalists(result, &by_bracket)) {
        model.training = json!({ "checkpoint": true, "finished_brackets": all.len() });
        save(&model);
    }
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
    let multiplies = config.multiplies();
    if !seeds && !refines && !multiplies {
        return assemble(first, finalists);
    }
    let (_, data) = search_data(&task, config, &first.groups);
    let inputs = first.header.params.len() + 1;
    if seeds && !add_sibling_seeds(first, &mut finalists, &data, inputs, families) {
        // No finite candidate for some network: assemble says so.
        return assemble(first, finalists);
    }
    let passes = [
        (refines, refine::Edits::Swaps),
        (multiplies, refine::Edits::Products),
    ];
    for (_, edits) in passes.into_iter().filter(|(on, _)| *on) {
        add_refined(first, &mut finalists, &data, inputs, families, edits);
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

/// Stages 3 and 4 of the merge: every network's refined candidates ([`refine`]) added to its
/// finalists, first those of the drops and swaps, then those of the products with an input.
fn add_refined(
    first: &ShardResult,
    finalists: &mut [Vec<crate::model::FrontEntry>],
    data: &[SearchData],
    inputs: usize,
    families: usize,
    edits: refine::Edits,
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
    let refined = refine::refined_finalists(&networks, &first.config, inputs, families, edits);
    for (mine, more) in finalists.iter_mut().zip(refined) {
        mine.extend(more);
    }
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
