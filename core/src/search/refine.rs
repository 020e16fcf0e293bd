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
//! Then the `multiply_candidates` simplest points of each network's front (everything found
//! so far, refined candidates included) try a product with an input ([`super::multiply`]):
//! every term of the output, and the whole output, times every input, each polished; the
//! best is kept if it at least halves the score, and the drops run again. That is for the
//! near miss that writes `γ₁·f(…)` as a difference of two nearly equal terms, or as a
//! function of γ₁ that matches only at the training grid's levels; so these edits are judged
//! with the level check where it applies, the drops and swaps by the validation score only.
//! The simplest points, not the best-scoring ones, because such a near miss is simple (two
//! terms) while the best-scoring candidates are the deep networks that fit everything.
//!
//! Refinement needs every bracket's result, so it runs where the shards are merged.

use rayon::prelude::*;

use super::bracket::{finish_pruned, finite_by_network, level_of, ranked, score_of, Finalist};
use super::data::SearchData;
use super::multiply::{multiply_edit, simplest};
use super::polish::{best_polished, nonzero_mask, polish, PolishConfig};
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

/// Which edits a refinement pass makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Edits {
    /// Term drops and unit swaps, on the best-scoring finalists.
    Swaps,
    /// Products with an input, on the simplest points of the front.
    Products,
}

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
    let trials = trials
        .into_iter()
        .map(|t| {
            let mask = nonzero_mask(&t);
            (t, mask)
        })
        .collect();
    let score = |n: &Network| score_of(n, data);
    best_polished(trials, &data.fit, polish_config, &score, floor).map(|(s, n)| (s, n, tried))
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
    edits: Edits,
) -> Vec<Vec<FrontEntry>> {
    let runs = match edits {
        Edits::Swaps => config.refines(),
        Edits::Products => config.multiplies(),
    };
    if !runs {
        return vec![Vec::new(); networks.len()];
    }
    let jobs: Vec<(usize, usize, usize)> = networks
        .iter()
        .enumerate()
        .flat_map(|(g, n)| {
            match edits {
                Edits::Swaps => chosen(n.finalists, n.floor, config.refine_candidates),
                Edits::Products => simplest(n.finalists, n.floor, config.multiply_candidates),
            }
            .into_iter()
            .enumerate()
            .map(move |(rank, i)| (g, rank, i))
        })
        .collect();
    let last = config.polish_iterations.last().copied().unwrap_or(0);
    let drops = PruneConfig {
        tolerance: f64::INFINITY,
        slack: config.term_slack,
        max_attempts: config.refine_attempts,
        polish: PolishConfig::with_iterations(last.min(super::bracket::PRUNE_POLISH_CAP)),
        keep_unpolished: false,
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
            let (stream, label) = match edits {
                Edits::Swaps => (families + 1, "refined"),
                Edits::Products => (families + 2, "multiplied"),
            };
            let edited = match edits {
                Edits::Swaps => edit(fitted.network, n.data, n.floor, config, &drops),
                Edits::Products => {
                    let judge = |net: &Network| {
                        let level = level_of(net, n.data, config, (stream << 16) + rank);
                        ranked(score_of(net, n.data), level)
                    };
                    multiply_edit(fitted.network, n.data, n.floor, config, &drops, &judge)
                }
            };
            let Some(edited) = edited else {
                // Nothing changed: the finalist is already on the front as it is.
                return (g, None);
            };
            let finalist = Finalist {
                outputs: n.outputs,
                floor: n.floor,
                restart: (stream << 16) + rank,
                family: format!("{}, {label}", source.family),
                l1: source.l1,
                start: source.start,
            };
            (g, Some(finish_pruned(&edited, n.data, config, &finalist)))
        })
        .collect();
    finite_by_network(networks.len(), entries)
}

#[cfg(test)]
mod tests {
    use super::super::multiply::best_product;
    use super::*;
    use crate::data::Samples;
    use crate::network::Architecture;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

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
            cancellation_limit: 0.0,
        }
    }

    fn drops(config: &SearchConfig) -> PruneConfig {
        PruneConfig {
            tolerance: f64::INFINITY,
            slack: config.term_slack,
            max_attempts: config.refine_attempts,
            polish: PolishConfig::with_iterations(300),
            keep_unpolished: false,
        }
    }

    const FLOOR: f64 = 1e-26;

    /// A front entry of a one-unit network with `score` and `complexity`.
    fn entry(score: f64, complexity: usize) -> FrontEntry {
        let net = Network::zeros(Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[UnitKind::Id])],
            outputs: 1,
        });
        let mut e = FrontEntry::scored(&[0], &net, score, "f");
        e.complexity = complexity;
        e
    }

    #[test]
    fn a_large_term_that_another_one_cancels_is_dropped() {
        // y = 0.5·g·t + 0.3·t, written with two identity units on t (2.0 and −1.7): either
        // changes the outputs by far more than the bracket pruner's 1 % tolerance, but after
        // one goes the other polishes to 0.3.
        let law = |g: f64, t: f64| 0.5 * g * t + 0.3 * t;
        let d = data(&law);
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[UnitKind::Id, UnitKind::Id, UnitKind::Mul])],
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
            hidden: vec![UnitCounts::of(&[UnitKind::Id, UnitKind::Cos])],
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
    fn a_product_with_an_input_turns_a_finite_difference_into_the_law() {
        // y = g·sin(3t), written as the zoo's dev half showed it: two sinusoids of t whose
        // difference is a finite difference in g, 1000·sin(3t + 0.001·g − π/2) + 1000·cos(3t).
        let law = |g: f64, t: f64| g * (3.0 * t).sin();
        let d = data(&law);
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts::of(&[UnitKind::Sin, UnitKind::Cos])],
            outputs: 1,
        };
        #[rustfmt::skip]
        let params = vec![
            0.001, 3.0, // sin: 0.001·g + 3t
            0.0, 3.0, // cos: 3t
            -std::f64::consts::FRAC_PI_2, 0.0, // biases
            1000.0, 1000.0, // output weights
            0.0,
        ];
        let net = Network::from_params(arch, params).unwrap();
        let near = super::super::bracket::score_of(&net, &d);
        assert!(near > 1e-9 && near < 1e-2, "{near:e}");
        let config = SearchConfig::standard();
        let judge = |n: &Network| score_of(n, &d);
        let polish_config = PolishConfig::with_iterations(300);
        let (score, _, tried) = best_product(&net, 64, &d, FLOOR, &polish_config, &judge).unwrap();
        // Two terms (with and without the rest) and the whole output, times two inputs.
        assert_eq!(tried, 10);
        assert!(score < FLOOR, "{score:e}");
        let edited = multiply_edit(net, &d, FLOOR, &config, &drops(&config), &judge).unwrap();
        let score = super::super::bracket::score_of(&edited, &d);
        assert!(score < FLOOR, "{score:e}");
        // The law is 3 parameters (the product's weights on g and sin, sin's on t) and the
        // output weight; the drops leave little more.
        assert!(edited.nonzero_count() <= 8, "{}", edited.nonzero_count());
    }

    #[test]
    fn the_simplest_front_points_are_the_product_candidates() {
        // Front: (2, 1e-3), (5, 1e-6), (9, 1e-30); (6, 1e-4) is dominated.
        let finalists = vec![
            entry(1e-30, 9),
            entry(1e-4, 6),
            entry(1e-3, 2),
            entry(f64::NAN, 1),
            entry(1e-6, 5),
        ];
        assert_eq!(simplest(&finalists, 1e-26, 2), vec![2, 4]);
        assert_eq!(simplest(&finalists, 1e-26, 9), vec![2, 4, 0]);
    }

    #[test]
    fn the_candidates_are_the_lowest_scores_simplest_first_at_the_floor() {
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
