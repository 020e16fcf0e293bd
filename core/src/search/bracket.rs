//! One bracket of the search: a family's candidates (L1 weights × starts) for one network,
//! trained, polished and narrowed down by successive halving, and its finalists pruned and
//! refitted.
//!
//! Rung 0 trains every candidate with Adam (the three phases, §3.4) and polishes it with
//! `polish_iterations[0]` Levenberg–Marquardt iterations; each later rung keeps the best
//! `1/eta` by validation score and polishes them further, so the polishing budget goes to the
//! candidates that earn it. The survivors of the last rung (`finalists`) have their terms
//! pruned, are polished once more and refitted on every training demonstration.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;

use super::conditioning::cancellation;
use super::data::SearchData;
use super::levels::level_score;
use super::polish::{nonzero_mask, polish, PolishConfig};
use super::prune::{prune, PruneConfig};
use super::space::Family;
use super::SearchConfig;
use crate::domain::Domain;
use crate::model::{network_to_file, FrontEntry};
use crate::network::Network;
use crate::train::mse_on;
use crate::train::{Outcome, Progress, TrainData};

/// What a bracket reports while it runs.
pub(super) struct Tally<'a> {
    /// Candidates whose fate is decided, over all brackets.
    pub done: &'a AtomicUsize,
    /// Lowest validation score so far, over all brackets.
    pub best: &'a Mutex<f64>,
    /// Called after every decided candidate with `(done, best)`.
    pub report: &'a (dyn Fn(usize, f64) + Sync),
    /// Training progress of each start.
    pub training: &'a (dyn Fn(&Progress) + Sync),
    /// Whether the search's time budget has run out (`None`: no budget).
    pub stop: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl Tally<'_> {
    /// Whether the time budget has run out.
    pub(super) fn out_of_time(&self) -> bool {
        self.stop.is_some_and(|stop| stop())
    }

    /// Counts `n` more candidates as decided, the best of them at `score`.
    pub(super) fn decided(&self, n: usize, score: f64) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        let best = {
            let mut b = match self.best.lock() {
                Ok(b) => b,
                Err(poisoned) => poisoned.into_inner(),
            };
            if score < *b {
                *b = score;
            }
            *b
        };
        (self.report)(done, best);
    }
}

/// A candidate during the halving.
struct Live {
    index: usize,
    l1: f64,
    start: usize,
    network: Network,
    score: f64,
}

/// Where a bracket sits in the search.
pub(super) struct BracketPlace<'a> {
    /// Network (group) index in the model; the random streams are `(seed, restart, group)`.
    pub group: usize,
    /// Index of the family in the space.
    pub family_index: usize,
    /// The family.
    pub family: &'a Family,
    /// The domain, for the trainer (the penalty is off, so only its shape matters).
    pub domain: &'a Domain,
    /// Scores up to this count as equal (round-off).
    pub floor: f64,
    /// The model outputs of this network.
    pub outputs: &'a [usize],
    /// Starts of the family that an earlier round ran (0 in the first round): this bracket's
    /// starts are numbered from here, so that a second round's candidates are the ones a
    /// bracket with more starts would have had, random streams included.
    pub first_start: usize,
}

/// The validation score of a network: edge MSE if there is an edge, else the time-step MSE.
pub(super) fn score_of(net: &Network, data: &SearchData) -> f64 {
    if data.cancellation_limit > 0.0 && cancellation(net, &data.fit) > data.cancellation_limit {
        return f64::INFINITY;
    }
    let s = if data.edge.is_empty() {
        mse_on(net, &data.steps)
    } else {
        mse_on(net, &data.edge)
    };
    if s.is_finite() {
        s
    } else {
        f64::INFINITY
    }
}

/// The restart index of candidate `index` of a bracket: unique per network, since brackets
/// hold fewer than 2¹⁶ candidates; it keys every random stream of the candidate.
fn restart_of(place: &BracketPlace<'_>, index: usize) -> usize {
    (place.family_index << 16) + index
}

/// The level score of candidate `restart` of a bracket, where the level check applies.
pub(super) fn level_of(
    net: &Network,
    data: &SearchData,
    config: &SearchConfig,
    restart: usize,
) -> Option<f64> {
    if config.level_iterations == 0 {
        return None;
    }
    let seed = config.seed ^ (restart as u64).wrapping_mul(0xd1b5_4a32_d192_ed03);
    level_score(net, &data.faces, config.level_iterations, seed)
}

/// The score a candidate ranks by: its validation score, or its level score where larger.
pub(super) fn ranked(score: f64, level: Option<f64>) -> f64 {
    level.map_or(score, |l| score.max(l))
}

/// Runs one bracket; returns its finalists as front entries (not yet on a front).
pub(super) fn run_bracket(
    data: &SearchData,
    place: &BracketPlace<'_>,
    config: &SearchConfig,
    tally: &Tally<'_>,
) -> Vec<FrontEntry> {
    let mut live = first_rung(data, place, config, tally);
    // Later rungs: keep the best 1/eta, polish further (none once the time budget is out: the
    // rung-0 leaders go straight to the finish).
    for &iterations in config.polish_iterations.iter().skip(1) {
        if tally.out_of_time() {
            break;
        }
        live = later_rung(live, iterations, data, place, config, tally);
    }
    order(&mut live, place.floor);
    let keep = config.finalists.min(live.len());
    for gone in live.drain(keep..) {
        tally.decided(1, gone.score);
    }
    live.retain(|c| c.score.is_finite());
    live.into_par_iter()
        .map(|c| {
            let finalist = Finalist {
                outputs: place.outputs,
                floor: place.floor,
                restart: restart_of(place, c.index),
                family: place.family.label(),
                l1: c.l1,
                start: c.start,
            };
            let entry = finish(&c.network, data, config, &finalist);
            tally.decided(1, entry.score);
            entry
        })
        // A finish can end where no score is finite (a polish that diverged, or terms that
        // cancel past `cancellation_limit`): such a finalist leaves the bracket, as the ones
        // of rung 0 do, rather than reach the merge, which refuses it.
        .filter(|entry: &FrontEntry| entry.score.is_finite())
        .collect()
}

/// Rung 0: every candidate of the bracket trained and polished; the ones whose training did
/// not complete are decided here.
fn first_rung(
    data: &SearchData,
    place: &BracketPlace<'_>,
    config: &SearchConfig,
    tally: &Tally<'_>,
) -> Vec<Live> {
    let per = config.space.per_bracket(place.family);
    let starts = place.family.starts;
    let all_starts = place.first_start + starts;
    let train_data = TrainData {
        fit: &data.fit,
        holdout: &data.steps,
        domain: place.domain,
        workspace: None,
        network: place.group,
    };
    let first = config.polish_iterations.first().copied().unwrap_or(0);
    (0..per)
        .into_par_iter()
        .filter_map(|j| {
            let (li, start) = (j / starts, place.first_start + j % starts);
            let index = li * all_starts + start;
            let l1 = config.space.l1[li];
            let tc = config.train_config(place.family, l1, data.fit.inputs);
            let restart = restart_of(place, index);
            let run = crate::train::run_start(&train_data, &tc, restart, tally.training);
            if run.outcome != Outcome::Completed {
                tally.decided(1, f64::INFINITY);
                return None;
            }
            let net = run.network;
            let polished = polish(
                &net,
                &nonzero_mask(&net),
                &data.fit,
                &PolishConfig::with_iterations(first),
            );
            // Without an edge the time steps measure interpolation only, which cannot rank
            // structures under noise; the vertex folds then rank from the first rung.
            let score = if data.edge.is_empty() {
                ranked(
                    score_of(&polished.network, data),
                    level_of(&polished.network, data, config, restart),
                )
            } else {
                score_of(&polished.network, data)
            };
            Some(Live {
                index,
                l1,
                start,
                network: polished.network,
                score,
            })
        })
        .collect()
}

/// Best first by score (below the floor counted as the floor), then fewer parameters, then
/// the candidate's index.
fn order(live: &mut [Live], floor: f64) {
    live.sort_by(|a, b| {
        a.score
            .max(floor)
            .total_cmp(&b.score.max(floor))
            .then(a.network.nonzero_count().cmp(&b.network.nonzero_count()))
            .then(a.index.cmp(&b.index))
    })
}

/// A later rung: the best `1/eta` of `live` (at least `finalists`) kept and polished for
/// `iterations` more, ranked with the level check; the rest are decided here.
fn later_rung(
    mut live: Vec<Live>,
    iterations: usize,
    data: &SearchData,
    place: &BracketPlace<'_>,
    config: &SearchConfig,
    tally: &Tally<'_>,
) -> Vec<Live> {
    order(&mut live, place.floor);
    let keep = live
        .len()
        .div_ceil(config.eta.max(2))
        .max(config.finalists)
        .min(live.len());
    for gone in live.drain(keep..) {
        tally.decided(1, gone.score);
    }
    live.into_par_iter()
        .map(|c| {
            let p = polish(
                &c.network,
                &nonzero_mask(&c.network),
                &data.fit,
                &PolishConfig::with_iterations(iterations),
            );
            // From the second rung on, where the candidates have nearly converged, the
            // level check joins the ranking (rung 0's fits are too rough for it).
            let score = ranked(
                score_of(&p.network, data),
                level_of(&p.network, data, config, restart_of(place, c.index)),
            );
            Live {
                network: p.network,
                score,
                ..c
            }
        })
        .collect()
}

/// What a finalist records about where it came from.
pub(super) struct Finalist<'a> {
    /// The model outputs of its network.
    pub outputs: &'a [usize],
    /// Scores up to this count as equal (round-off).
    pub floor: f64,
    /// The restart index that keys its level check's random stream.
    pub restart: usize,
    /// Its family label.
    pub family: String,
    /// Its L1 weight.
    pub l1: f64,
    /// Its start within the family and L1 weight.
    pub start: usize,
}

/// A finalist fitted on the inner demonstrations, made into a front entry: its terms pruned,
/// polished to convergence, scored (with the level check where it applies) and refitted on
/// every training demonstration.
pub(super) fn finish(
    net: &Network,
    data: &SearchData,
    config: &SearchConfig,
    finalist: &Finalist<'_>,
) -> FrontEntry {
    finish_from(net, data, config, finalist, false)
}

/// [`finish`] for a closed-form finalist, which starts at a least-squares optimum: a drop
/// that already scores within the slack is kept without polishing
/// ([`PruneConfig::keep_unpolished`]).
pub(super) fn finish_closed_form(
    net: &Network,
    data: &SearchData,
    config: &SearchConfig,
    finalist: &Finalist<'_>,
) -> FrontEntry {
    finish_from(net, data, config, finalist, true)
}

fn finish_from(
    net: &Network,
    data: &SearchData,
    config: &SearchConfig,
    finalist: &Finalist<'_>,
    keep_unpolished: bool,
) -> FrontEntry {
    let last = config.polish_iterations.last().copied().unwrap_or(0);
    let prune_config = PruneConfig {
        tolerance: config.term_tolerance,
        slack: config.term_slack,
        max_attempts: config.term_attempts,
        polish: PolishConfig::with_iterations(last.min(PRUNE_POLISH_CAP)),
        keep_unpolished,
    };
    let score = |n: &Network| score_of(n, data);
    let pruned = prune(net, &data.fit, &score, finalist.floor, &prune_config);
    finish_pruned(&pruned.network, data, config, finalist)
}

/// The entries of a later stage gathered per network, in the order given: `entries` pairs a
/// network's index with its entry, if it made one, and an entry without a finite score is
/// dropped (the merge refuses a front point it cannot rank).
pub(super) fn finite_by_network(
    networks: usize,
    entries: Vec<(usize, Option<FrontEntry>)>,
) -> Vec<Vec<FrontEntry>> {
    let mut out = vec![Vec::new(); networks];
    for (g, entry) in entries {
        out[g].extend(entry.filter(|e| e.score.is_finite()));
    }
    out
}

/// Most Levenberg–Marquardt iterations after one dropped term: a drop that is right lands
/// within a few dozen, and the finish polishes to convergence anyway.
pub(super) const PRUNE_POLISH_CAP: usize = 300;

/// A finalist whose terms are already pruned, made into a front entry as [`finish`] does.
pub(super) fn finish_pruned(
    pruned: &Network,
    data: &SearchData,
    config: &SearchConfig,
    finalist: &Finalist<'_>,
) -> FrontEntry {
    let last = config.polish_iterations.last().copied().unwrap_or(0);
    let final_fit = polish(
        pruned,
        &nonzero_mask(pruned),
        &data.fit,
        &PolishConfig::with_iterations(last),
    );
    let net = final_fit.network;
    let level_mse = level_of(&net, data, config, finalist.restart);
    let score = ranked(score_of(&net, data), level_mse);
    let edge_mse = (!data.edge.is_empty()).then(|| mse_on(&net, &data.edge));
    let steps_mse = mse_on(&net, &data.steps);
    let refit = polish(
        &net,
        &nonzero_mask(&net),
        &data.all,
        &PolishConfig::with_iterations(last),
    );
    let training_mse = mse_on(&refit.network, &data.all);
    FrontEntry {
        complexity: refit.network.nonzero_count(),
        score,
        edge_mse,
        level_mse,
        steps_mse,
        training_mse,
        family: finalist.family.clone(),
        l1: finalist.l1,
        start: finalist.start,
        network: network_to_file(finalist.outputs, &refit.network),
    }
}
