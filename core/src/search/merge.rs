//! Stages 2 to 5 of the search, after every shard has run: the shards checked against each
//! other ([`merge`]), the bracket finalists of every network, the sibling seeds, symbolic
//! refinement, the polynomials, and the front and pick of each network ([`assemble`]).

use std::sync::atomic::AtomicUsize;
use std::sync::Mutex;

use serde_json::json;

use super::allocator::SecondRound;
use super::allocator::{add_second_round, chosen_families, run_second_round, RoundInputs};
use super::bracket::Tally;
use super::data::{search_data, SearchData};
use super::shard::{check_same_search, check_shard_contents, check_shard_set, shard_task};
use super::shard::{BracketResult, ShardResult};
use super::{closed_form, front, refine, seeded, SearchConfig, PICK_RULE};
use crate::data::Task;
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::model::{Model, NetworkFront, SearchRecord, SubNetwork};

/// Combines the shards of one search into its model: per network, the finalists of every
/// bracket in bracket order, their Pareto front and the pick.
///
/// The stages: [`gathered_brackets`] (the shards checked against each other), the sibling
/// seeds, refinement (drops and swaps, then products), the polynomials, [`assemble`].
pub fn merge(shards: &[ShardResult]) -> Result<Model> {
    let Gathered {
        first,
        task,
        by_bracket,
        complete,
    } = gathered_brackets(shards)?;
    let mut finalists = bracket_finalists(first, &by_bracket);
    let config = &first.config;
    let families = config.space.families().len();
    let polynomials = config.fits_polynomials();
    if !complete {
        // The closed-form finalists need no bracket: a budget-stopped search keeps them, and
        // the second-round brackets that finished.
        if let Some(second) = &first.second_round {
            add_second_round(first, &mut finalists, second);
        }
        if polynomials {
            let data = || search_data(&task, &first.groups, config).1;
            add_polynomials(first, &mut finalists, data, families);
        }
        return assemble_partial(first, finalists, &by_bracket);
    }
    let seeds = config.sibling_seeds && first.groups.len() > 1;
    let refines = config.refines();
    let multiplies = config.multiplies();
    if !seeds && !refines && !multiplies && !polynomials && config.second_round.is_none() {
        return assemble(first, finalists);
    }
    let (_, data) = search_data(&task, &first.groups, config);
    // The whole search fitted its closed forms before the brackets; a sharded one fits them
    // here, once (the second round reads them, and they join the finalists last).
    let closed = polynomials.then(|| match &first.closed_form {
        Some(fitted) => fitted.clone(),
        None => closed_form_finalists(first, &data, families, None, &|| ()),
    });
    if let Some(round) = &config.second_round {
        let second = match &first.second_round {
            Some(second) => second.clone(),
            None => merged_second_round(first, &by_bracket, &data, &task, round, closed.as_deref()),
        };
        add_second_round(first, &mut finalists, &second);
    }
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
    // After refinement, which edits the simplest points of the front: a polynomial of one or
    // two monomials is simple, and would take the place of the near miss a product fixes.
    for (mine, more) in finalists.iter_mut().zip(closed.into_iter().flatten()) {
        mine.extend(more);
    }
    assemble(first, finalists)
}

/// The second round of a sharded search, run here from its shards' brackets and its closed
/// forms `closed` (the same ones the whole search in one process runs).
fn merged_second_round(
    first: &ShardResult,
    by_bracket: &[Option<&BracketResult>],
    data: &[SearchData],
    task: &Task,
    round: &SecondRound,
    closed: Option<&[Vec<crate::model::FrontEntry>]>,
) -> Vec<BracketResult> {
    let chosen = chosen_families(first, by_bracket, closed, round);
    let done = AtomicUsize::new(0);
    let best = Mutex::new(f64::INFINITY);
    let tally = Tally {
        done: &done,
        best: &best,
        report: &|_, _| {},
        training: &|_| {},
        stop: None,
    };
    let inputs = RoundInputs {
        first,
        data,
        domain: &task.domain,
        chosen: &chosen,
    };
    run_second_round(&inputs, round, &tally, &|_| ()).0
}

/// What the shards of one search hold once checked against each other.
struct Gathered<'a> {
    /// The first shard: its record stands for the search's.
    first: &'a ShardResult,
    /// The task its demonstrations make (the fingerprint names them).
    task: Task,
    /// Every bracket's result, indexed by bracket (`None` where a budget stopped it).
    by_bracket: Vec<Option<&'a BracketResult>>,
    /// Whether every shard ran all of its brackets.
    complete: bool,
}

/// Stage 1 of the merge: the shards checked to be every shard of one search, each once, with
/// contents that match their header, and their brackets put in bracket order.
fn gathered_brackets(shards: &[ShardResult]) -> Result<Gathered<'_>> {
    let bad = |reason: String| Error::InvalidShards { reason };
    let Some(first) = shards.first() else {
        return Err(bad("no shards".into()));
    };
    check_shard_set(shards)?;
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
    Ok(Gathered {
        first,
        task,
        by_bracket,
        complete,
    })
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

/// After refinement (stage 4): every network's polynomial finalists ([`closed_form`]), those
/// the shard computed before its brackets if it did (the same ones: they depend only on the
/// demonstrations and the configuration).
fn add_polynomials(
    first: &ShardResult,
    finalists: &mut [Vec<crate::model::FrontEntry>],
    data: impl FnOnce() -> Vec<SearchData>,
    families: usize,
) {
    let fitted = match &first.closed_form {
        Some(fitted) => fitted.clone(),
        None => closed_form_finalists(first, &data(), families, None, &|| ()),
    };
    for (mine, more) in finalists.iter_mut().zip(fitted) {
        mine.extend(more);
    }
}

/// The closed-form finalists of every network of the search `first` records, on its `data`;
/// `progress` sees them as they come ([`closed_form::polynomial_finalists`]).
pub(super) fn closed_form_finalists(
    first: &ShardResult,
    data: &[SearchData],
    families: usize,
    progress: Option<closed_form::Progress<'_>>,
    heartbeat: &(dyn Fn() + Sync),
) -> Vec<Vec<crate::model::FrontEntry>> {
    let h = &first.header;
    let domain: Vec<[f64; 2]> = h
        .feature_box
        .iter()
        .chain([&h.time_range])
        .copied()
        .collect();
    let networks: Vec<closed_form::Fittable<'_>> = first
        .groups
        .iter()
        .enumerate()
        .map(|(g, outputs)| closed_form::Fittable {
            data: &data[g],
            outputs,
            floor: first.floors[g],
            domain: &domain,
        })
        .collect();
    closed_form::polynomial_finalists(&networks, &first.config, families, progress, heartbeat)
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
pub(super) fn bracket_finalists(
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
pub(super) fn assemble(
    meta: &ShardResult,
    finalists: Vec<Vec<crate::model::FrontEntry>>,
) -> Result<Model> {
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

/// The model of a search whose time budget ran out: the finished brackets' finalists and the
/// closed-form ones, without the sibling seeds (they start from every network's pick, which
/// needs all brackets) or refinement, and a record of what ran. Refused with a clear reason if
/// some network has no candidate.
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
