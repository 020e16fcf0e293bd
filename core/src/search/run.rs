//! Stage 1 of the search: the brackets of one shard ([`run_shard`]), each trained, polished,
//! pruned and scored on its own, with the progress tally, the round-off floors and the record
//! of what the shard searched that [`super::merge`] checks.

use std::sync::atomic::AtomicUsize;
use std::sync::Mutex;

use rayon::prelude::*;
use serde_json::json;

use super::allocator::SecondRound;
use super::allocator::{add_second_round, chosen_families, run_second_round, RoundInputs};
use super::bracket::{run_bracket, BracketPlace, Tally};
use super::data::{search_data, SearchData};
use super::edge::EdgeSplit;
use super::levels::Held;
use super::merge::{assemble, bracket_finalists, closed_form_finalists};
use super::shard::{
    fingerprint, header, BracketResult, Shard, ShardResult, SHARD_FORMAT, SHARD_VERSION,
};
use super::{Observer, SearchConfig, SearchProgress};
use crate::data::{Split, Task};
use crate::error::{Error, Result};
use crate::model::{FrontEntry, LevelFace, Model};

/// The networks of a search: `groups`, or one network per output when it is empty.
pub fn network_groups(task: &Task, groups: &[Vec<usize>]) -> Vec<Vec<usize>> {
    if groups.is_empty() {
        (0..task.outputs.len()).map(|o| vec![o]).collect()
    } else {
        groups.to_vec()
    }
}

/// Candidates one shard trains, over all its brackets.
///
/// The whole search counts its second round's most ([`SecondRound::candidates`]); a shard's
/// second round runs where the shards are merged.
pub fn shard_candidates(config: &SearchConfig, groups: usize, shard: Shard) -> usize {
    let families = config.space.families();
    let first: usize = (0..groups * families.len())
        .filter(|&b| shard.takes(b))
        .map(|b| config.space.per_bracket(&families[b % families.len()]))
        .sum();
    let second = match config.second_round {
        Some(round) if shard == Shard::WHOLE => groups * round.candidates(config),
        _ => 0,
    };
    first + second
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
    let (split, data) = search_data(task, &groups, &config);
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
    let checkpoint = observer.checkpoint.filter(|_| shard == Shard::WHOLE);
    // The whole search in one process fits its closed forms first (they need no bracket, and
    // take seconds): its checkpoints and a budget-stopped model then hold them from the start,
    // and a checkpoint follows each one, so that a law of few terms is out at once.
    if shard == Shard::WHOLE && config.fits_polynomials() {
        // Progress as it stands after each closed form: a caller's cancellation point (the
        // Python package's Ctrl-C unwinds out of it), as the brackets' progress is.
        let heartbeat = || report(0, f64::INFINITY);
        let closed = fit_closed_forms(&result, &data, families.len(), checkpoint, &heartbeat);
        result.closed_form = Some(closed);
    }
    let has_closed_form = networks_with_closed_form(&result);
    let finished: Mutex<Vec<BracketResult>> = Mutex::new(Vec::new());
    let started: Vec<std::sync::atomic::AtomicBool> = (0..groups.len())
        .map(|_| std::sync::atomic::AtomicBool::new(false))
        .collect();
    if let Some(save) = checkpoint {
        save_checkpoint(&result, &finished, None, save);
    }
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
                first_start: 0,
            };
            // Out of time, a bracket still runs if it is its network's first and the network
            // has no closed-form candidate, so that every network has a candidate.
            let first = !started[g].swap(true, std::sync::atomic::Ordering::Relaxed);
            if (!first || has_closed_form[g]) && tally.out_of_time() {
                return None;
            }
            let done = BracketResult {
                bracket: b,
                finalists: run_bracket(&data[g], &place, &config, &tally),
            };
            if let Some(save) = checkpoint {
                save_checkpoint(&result, &finished, Some(&done), save);
            }
            Some(done)
        })
        .collect();
    result.complete = results.iter().all(Option::is_some);
    let mut results: Vec<BracketResult> = results.into_iter().flatten().collect();
    results.sort_by_key(|r| r.bracket);
    result.brackets = results;
    if let Some(round) = config.second_round.filter(|_| shard == Shard::WHOLE) {
        if result.complete {
            let (second, complete) = second_round(&result, &data, task, &round, &tally, checkpoint);
            result.second_round = Some(second);
            result.complete = complete;
        }
    }
    Ok(result)
}

/// The allocator's second round of the whole search ([`super::allocator`]), with a
/// checkpoint after each of its brackets where `checkpoint` asks for them; the candidates of
/// the families it does not train are counted as decided.
fn second_round(
    result: &ShardResult,
    data: &[SearchData],
    task: &Task,
    round: &SecondRound,
    tally: &Tally<'_>,
    checkpoint: Option<&(dyn Fn(&Model) + Sync)>,
) -> (Vec<BracketResult>, bool) {
    let finished: Mutex<Vec<BracketResult>> = Mutex::new(Vec::new());
    let done = |r: &BracketResult| {
        if let Some(save) = checkpoint {
            save_second_round_checkpoint(result, &finished, r, save);
        }
    };
    let by_bracket = by_bracket(result, &result.brackets);
    let chosen = chosen_families(result, &by_bracket, result.closed_form.as_deref(), round);
    // The progress total counted every network's most (`shard_candidates`).
    let per_family = result.config.space.l1.len() * round.starts;
    let trained = chosen.iter().map(Vec::len).sum::<usize>() * per_family;
    tally.decided(
        result.groups.len() * round.candidates(&result.config) - trained,
        f64::INFINITY,
    );
    let inputs = RoundInputs {
        first: result,
        data,
        domain: &task.domain,
        chosen: &chosen,
    };
    run_second_round(&inputs, round, tally, &done)
}

/// The first-round `brackets` of the search `result` records, indexed by bracket (`None`
/// where there is none).
fn by_bracket<'a>(
    result: &ShardResult,
    brackets: &'a [BracketResult],
) -> Vec<Option<&'a BracketResult>> {
    let slots = result.groups.len() * result.config.space.families().len();
    let mut by: Vec<Option<&BracketResult>> = vec![None; slots];
    for b in brackets {
        if let Some(slot) = by.get_mut(b.bracket) {
            *slot = Some(b);
        }
    }
    by
}

/// Every network's closed-form finalists (stage 4's polynomials, Laurent polynomials,
/// reciprocals and scaled bases), with a checkpoint after each one when `checkpoint` asks for
/// them, and `heartbeat` called after each one.
fn fit_closed_forms(
    result: &ShardResult,
    data: &[SearchData],
    families: usize,
    checkpoint: Option<&(dyn Fn(&Model) + Sync)>,
    heartbeat: &(dyn Fn() + Sync),
) -> Vec<Vec<FrontEntry>> {
    let no_brackets = vec![None; result.groups.len() * families];
    let progress = |closed: &[Vec<FrontEntry>]| {
        if let Some(save) = checkpoint {
            let finished = closed.iter().map(Vec::len).sum::<usize>();
            let training = json!({
                "checkpoint": true,
                "finished_brackets": 0,
                "finished_closed_forms": finished,
            });
            save_model(
                result,
                bracket_finalists(result, &no_brackets),
                closed,
                training,
                save,
            );
        }
    };
    // Without a checkpoint to write, the closed forms are not gathered as they come.
    let progress = checkpoint.map(|_| &progress as super::closed_form::Progress<'_>);
    closed_form_finalists(result, data, families, progress, heartbeat)
}

/// Per network, whether it has a closed-form candidate.
fn networks_with_closed_form(result: &ShardResult) -> Vec<bool> {
    (0..result.groups.len())
        .map(|g| {
            result
                .closed_form
                .as_ref()
                .is_some_and(|c| c.get(g).is_some_and(|f| !f.is_empty()))
        })
        .collect()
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
    // Recorded only where the check runs; every network has the same faces.
    let faces = match data.first() {
        Some(d) if config.level_iterations > 0 => d.faces.as_slice(),
        _ => &[],
    };
    let levels = faces
        .iter()
        .filter_map(|f| match f.held {
            Held::Level { param, level } => Some(LevelFace {
                param,
                level,
                demos: f.demos,
            }),
            Held::Vertex { .. } => None,
        })
        .collect();
    let vertices: Vec<Vec<f64>> = faces
        .iter()
        .filter_map(|f| match &f.held {
            Held::Vertex { gamma } => Some(gamma.clone()),
            Held::Level { .. } => None,
        })
        .collect();
    let (selection, edge) = match split {
        Some(s) => (
            "edge",
            s.edge
                .iter()
                .map(|&i| task.demos[i].gamma.clone())
                .collect(),
        ),
        None if !vertices.is_empty() => ("vertices", vertices),
        None => ("time-steps", Vec::new()),
    };
    ShardResult {
        format: SHARD_FORMAT.into(),
        version: SHARD_VERSION,
        shard: [shard.index, shard.count],
        fingerprint: fingerprint(task, config, groups),
        header: header(task),
        selection: selection.into(),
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
        closed_form: None,
        second_round: None,
    }
}

/// Adds the bracket `done` (if any) to the `finished` ones and passes the model they and the
/// closed-form finalists give to `save`, once every network has a candidate.
fn save_checkpoint(
    result: &ShardResult,
    finished: &Mutex<Vec<BracketResult>>,
    done: Option<&BracketResult>,
    save: &(dyn Fn(&Model) + Sync),
) {
    let mut all = match finished.lock() {
        Ok(f) => f,
        Err(poisoned) => poisoned.into_inner(),
    };
    all.extend(done.cloned());
    let by_bracket = by_bracket(result, &all);
    let closed = result.closed_form.as_deref().unwrap_or(&[]);
    let training = json!({ "checkpoint": true, "finished_brackets": all.len() });
    save_model(
        result,
        bracket_finalists(result, &by_bracket),
        closed,
        training,
        save,
    );
}

/// Adds the second-round bracket `done` to the `finished` ones and passes the model they, the
/// first round and the closed-form finalists give to `save`.
fn save_second_round_checkpoint(
    result: &ShardResult,
    finished: &Mutex<Vec<BracketResult>>,
    done: &BracketResult,
    save: &(dyn Fn(&Model) + Sync),
) {
    let mut all = match finished.lock() {
        Ok(f) => f,
        Err(poisoned) => poisoned.into_inner(),
    };
    all.push(done.clone());
    let mut finalists = bracket_finalists(result, &by_bracket(result, &result.brackets));
    add_second_round(result, &mut finalists, &all);
    let closed = result.closed_form.as_deref().unwrap_or(&[]);
    let training = json!({
        "checkpoint": true,
        "finished_brackets": result.brackets.len(),
        "finished_second_round": all.len(),
    });
    save_model(result, finalists, closed, training, save);
}

/// Passes the model of the bracket finalists `finalists` and the closed-form finalists `closed`
/// to `save`, its `training` record replaced, if every network has a candidate.
fn save_model(
    result: &ShardResult,
    mut finalists: Vec<Vec<FrontEntry>>,
    closed: &[Vec<FrontEntry>],
    training: serde_json::Value,
    save: &(dyn Fn(&Model) + Sync),
) {
    for (mine, more) in finalists.iter_mut().zip(closed) {
        mine.extend(more.iter().cloned());
    }
    if let Ok(mut model) = assemble(result, finalists) {
        model.training = training;
        save(&model);
    }
}
