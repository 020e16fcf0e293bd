//! Symbolic refinement: after every bracket and sibling seed has its finalists, the best few
//! of each network are edited term by term.
//!
//! A bracket finalist's pruning only tries terms whose removal barely changes the outputs
//! ([`SearchConfig::term_tolerance`]), since it runs on every finalist of every family. That
//! leaves a kind of near miss that the dev half of the law zoo showed three times (γt²/2 twice
//! and a robot arc): the law plus a pair of large terms that cancel each other over the
//! demonstrations, e.g. `0.5·γ·t² + 5.66·t − 34.1·t·exp(…) + …`, whose edge score sits at
//! 1e-10 instead of round-off. Removing one term of such a pair changes the outputs a lot,
//! but after Levenberg–Marquardt re-polishes the rest the network is the law.
//!
//! So the `refine_candidates` finalists of each network with the lowest validation scores
//! are polished on the inner demonstrations and then every term is tried, whatever its
//! contribution: it goes, the rest is re-polished, and the drop is kept when the validation
//! score stays within [`SearchConfig::term_slack`] of the score before the edits (plus the
//! round-off floor), i.e. when the score does not get worse at lower complexity. Each result
//! is finished like any finalist ([`super::bracket::finish`]) and joins the network's front,
//! where the pick weighs it by the same rule as the rest. Nothing here knows the task: the
//! candidates are ranked by the training demonstrations' validation score only.
//!
//! Refinement needs every bracket's result, so it runs where the shards are merged.

use rayon::prelude::*;

use super::bracket::{finish_pruned, Finalist};
use super::data::SearchData;
use super::polish::{nonzero_mask, polish, PolishConfig};
use super::prune::{prune, PruneConfig};
use super::swap::{live_units, one_input_kinds, swapped};
use super::SearchConfig;
use crate::model::FrontEntry;
use crate::network::Network;

/// A unit swap is kept only if it at least halves the validation score (above the floor):
/// a swap keeps the complexity, so it has to be clearly better, not better by round-off.
const SWAP_GAIN: f64 = 0.5;

/// Rounds of swaps, each followed by term drops.
const SWAP_ROUNDS: usize = 2;

/// The best of at most `budget` unit swaps of `net`, each polished: its validation score, the
/// network, and the number of swaps tried. `None` if no swap has a finite score.
fn best_swap(
    net: &Network,
    budget: usize,
    data: &SearchData,
    floor: f64,
    polish_config: &PolishConfig,
) -> Option<(f64, Network, usize)> {
    let trials: Vec<Network> = live_units(net)
        .into_iter()
        .flat_map(|(layer, output)| {
            one_input_kinds().filter_map(move |kind| swapped(net, layer, output, kind))
        })
        .take(budget)
        .collect();
    let tried = trials.len();
    let scored: Vec<(f64, Network)> = trials
        .into_par_iter()
        .map(|trial| {
            let p = polish(&trial, &nonzero_mask(&trial), &data.fit, polish_config);
            (super::bracket::score_of(&p.network, data), p.network)
        })
        .collect();
    // The first of equal scores, so that the result does not depend on the thread count.
    scored
        .into_iter()
        .filter(|(s, _)| s.is_finite())
        .min_by(|a, b| a.0.max(floor).total_cmp(&b.0.max(floor)))
        .map(|(s, n)| (s, n, tried))
}

/// The edits of one candidate: term drops, then rounds of the best unit swap followed by
/// drops again. `None` if no edit was kept.
fn edit(
    start: Network,
    data: &SearchData,
    floor: f64,
    config: &SearchConfig,
    drops: &PruneConfig,
) -> Option<Network> {
    let score = |net: &Network| super::bracket::score_of(net, data);
    let first = prune(&start, &data.fit, &score, floor, drops);
    let mut changed = first.dropped > 0;
    let (mut current, mut current_score) = (first.network, first.score);
    let mut budget = config.refine_attempts;
    for _ in 0..SWAP_ROUNDS {
        let Some((s, net, tried)) = best_swap(&current, budget, data, floor, &drops.polish) else {
            break;
        };
        budget -= tried;
        if s.max(floor) >= current_score.max(floor) * SWAP_GAIN {
            break;
        }
        let after = prune(&net, &data.fit, &score, floor, drops);
        (current, current_score) = (after.network, after.score);
        changed = true;
        if budget == 0 {
            break;
        }
    }
    changed.then_some(current)
}

/// One network of the merged search, as refinement sees it.
pub(super) struct Refinable<'a> {
    /// The search's samples of the network.
    pub data: &'a SearchData,
    /// The model outputs it produces.
    pub outputs: &'a [usize],
    /// Its round-off floor.
    pub floor: f64,
    /// Every finalist so far (brackets, then sibling seeds).
    pub finalists: &'a [FrontEntry],
}

/// Indices of the `count` finalists to refine: the lowest validation scores (up to the
/// floor they count as equal, and then the simpler goes first), finite ones only.
pub(super) fn chosen(finalists: &[FrontEntry], floor: f64, count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..finalists.len())
        .filter(|&i| finalists[i].score.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (&finalists[a], &finalists[b]);
        x.score
            .max(floor)
            .total_cmp(&y.score.max(floor))
            .then(x.complexity.cmp(&y.complexity))
            .then(a.cmp(&b))
    });
    order.truncate(count);
    order
}

/// The refined finalists of every network, in network order; each network's are in the
/// order of [`chosen`]. `inputs` counts the model's parameters and time; `families` is the
/// number of families in the space (it keys the level check's random streams apart from
/// every bracket's and sibling seed's).
pub(super) fn refined_finalists(
    networks: &[Refinable<'_>],
    config: &SearchConfig,
    inputs: usize,
    families: usize,
) -> Vec<Vec<FrontEntry>> {
    if !config.refines() {
        return vec![Vec::new(); networks.len()];
    }
    let jobs: Vec<(usize, usize, usize)> = networks
        .iter()
        .enumerate()
        .flat_map(|(g, n)| {
            chosen(n.finalists, n.floor, config.refine_candidates)
                .into_iter()
                .enumerate()
                .map(move |(rank, i)| (g, rank, i))
        })
        .collect();
    let last = config.polish_iterations.last().copied().unwrap_or(0);
    let edits = PruneConfig {
        tolerance: f64::INFINITY,
        slack: config.term_slack,
        max_attempts: config.refine_attempts,
        polish: PolishConfig::with_iterations(last.min(super::bracket::PRUNE_POLISH_CAP)),
    };
    let entries: Vec<(usize, Option<FrontEntry>)> = jobs
        .par_iter()
        .map(|&(g, rank, i)| {
            let n = &networks[g];
            let source = &n.finalists[i];
            let start = source.network_for(inputs);
            // The entry holds the refit on every demonstration; edits are judged on the inner
            // ones, like every finalist's.
            let fitted = polish(
                &start,
                &nonzero_mask(&start),
                &n.data.fit,
                &PolishConfig::with_iterations(last),
            );
            if !fitted.mse.is_finite() {
                return (g, None);
            }
            let Some(edited) = edit(fitted.network, n.data, n.floor, config, &edits) else {
                // Nothing changed: the finalist is already on the front as it is.
                return (g, None);
            };
            let finalist = Finalist {
                outputs: n.outputs,
                floor: n.floor,
                restart: ((families + 1) << 16) + rank,
                family: format!("{}, refined", source.family),
                l1: source.l1,
                start: source.start,
            };
            let entry = finish_pruned(&edited, n.data, config, &finalist);
            (g, entry.score.is_finite().then_some(entry))
        })
        .collect();
    let mut out = vec![Vec::new(); networks.len()];
    for (g, entry) in entries {
        out[g].extend(entry);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Samples;
    use crate::model::Measured;
    use crate::network::Architecture;
    use crate::units::UnitCounts;

    fn samples(law: &dyn Fn(f64, f64) -> f64, g0: f64, g1: f64) -> Samples {
        let mut s = Samples::empty(2, 1);
        for i in 0..5 {
            for j in 0..40 {
                let g = g0 + (g1 - g0) * i as f64 / 4.0;
                let t = j as f64 / 39.0;
                s.x.extend([g, t]);
                s.y.push(law(g, t));
            }
        }
        s
    }

    fn data(law: &dyn Fn(f64, f64) -> f64) -> SearchData {
        let fit = samples(law, 0.2, 1.0);
        SearchData {
            steps: fit.clone(),
            edge: samples(law, 1.2, 1.4),
            all: fit.clone(),
            fit,
            faces: Vec::new(),
        }
    }

    fn drops(config: &SearchConfig) -> PruneConfig {
        PruneConfig {
            tolerance: f64::INFINITY,
            slack: config.term_slack,
            max_attempts: config.refine_attempts,
            polish: PolishConfig::with_iterations(300),
        }
    }

    const FLOOR: f64 = 1e-26;

    #[test]
    fn a_large_term_that_another_one_cancels_is_dropped() {
        // y = 0.5·g·t + 0.3·t, written with two identity units on t (2.0 and −1.7): either
        // changes the outputs by far more than the bracket pruner's 1 % tolerance, but after
        // one goes the other polishes to 0.3.
        let law = |g: f64, t: f64| 0.5 * g * t + 0.3 * t;
        let d = data(&law);
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts {
                id: 2,
                mul: 1,
                ..UnitCounts::default()
            }],
            outputs: 1,
        };
        #[rustfmt::skip]
        let params = vec![
            0.0, 1.0, // id: t
            0.0, 1.0, // id: t
            1.0, 0.0, // mul a: g
            0.0, 1.0, // mul b: t
            0.0, 0.0, 0.0, 0.0, // biases
            2.0, -1.7, 0.5, // output weights
            0.0,
        ];
        let net = Network::from_params(arch, params).unwrap();
        let config = SearchConfig::standard();
        assert!(super::super::bracket::score_of(&net, &d) < FLOOR);
        let before = net.nonzero_count();
        let edited = edit(net, &d, FLOOR, &config, &drops(&config)).expect("an edit is kept");
        assert!(edited.nonzero_count() < before);
        let score = super::super::bracket::score_of(&edited, &d);
        assert!(score < FLOOR, "{score:e}");
    }

    #[test]
    fn the_best_swap_makes_a_unit_of_the_wrong_kind_the_law_s() {
        // y = 0.7·sin(3·t) + 0.2·g, and a network with a cosine whose bias was pruned where
        // the law has a sine: no polish of cos(w·t) reaches the law, the swap does.
        let law = |g: f64, t: f64| 0.7 * (3.0 * t).sin() + 0.2 * g;
        let d = data(&law);
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts {
                id: 1,
                cos: 1,
                ..UnitCounts::default()
            }],
            outputs: 1,
        };
        #[rustfmt::skip]
        let params = vec![
            1.0, 0.0, // id: g
            0.0, 1.3, // sin: t
            0.0, 0.0, // biases (pruned)
            0.2, 0.7, // output weights
            0.5,
        ];
        let net = Network::from_params(arch, params).unwrap();
        let stuck = super::super::bracket::score_of(&net, &d);
        assert!(stuck > 1e-3, "{stuck:e}");
        let polish_config = PolishConfig::with_iterations(300);
        let (score, swapped, tried) = best_swap(&net, 64, &d, FLOOR, &polish_config).unwrap();
        // Two live units of one input, eight other kinds each.
        assert_eq!(tried, 16);
        assert_eq!(swapped.architecture().hidden[0].sin, 1);
        assert_eq!(swapped.architecture().hidden[0].cos, 0);
        assert!(score < FLOOR, "{score:e}");
        // The budget caps the swaps tried.
        assert_eq!(best_swap(&net, 3, &d, FLOOR, &polish_config).unwrap().2, 3);
    }

    #[test]
    fn the_candidates_are_the_lowest_scores_simplest_first_at_the_floor() {
        let net = Network::zeros(Architecture {
            inputs: 2,
            hidden: vec![UnitCounts {
                id: 1,
                ..UnitCounts::default()
            }],
            outputs: 1,
        });
        let entry = |score: f64, complexity: usize| {
            let mut e = FrontEntry::new(&[0], &net, Measured::scored(score, "f"));
            e.complexity = complexity;
            e
        };
        let finalists = vec![
            entry(1e-3, 3),
            entry(1e-30, 9),
            entry(f64::INFINITY, 1),
            entry(1e-31, 4),
            entry(1e-8, 2),
        ];
        assert_eq!(chosen(&finalists, 1e-26, 3), vec![3, 1, 4]);
        assert_eq!(chosen(&finalists, 1e-26, 9), vec![3, 1, 4, 0]);
    }
}
